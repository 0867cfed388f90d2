#include "zeus/calibration/cloud_io.hpp"

#include <fmt/format.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "zeus/calibration/error.hpp"

namespace zeus::calibration {
namespace {

double read_field(const std::uint8_t* p, std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case pcl::PCLPointField::UINT8:
      return *p;
    case pcl::PCLPointField::INT16: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case pcl::PCLPointField::UINT16: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case pcl::PCLPointField::INT32: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::UINT32: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::FLOAT32: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::FLOAT64: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
    default:
      return std::nan("");
  }
}

Cloud load_pcd(const std::filesystem::path& path) {
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  if (!std::filesystem::exists(path))
    throw InputError(fmt::format("{}: cannot open", path.string()));
  // PCL's reader trusts the header; a file that is not a PCD can crash it, so the header is
  // checked on its own first.
  {
    pcl::PCLPointCloud2 header;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0, data_type = 0;
    unsigned int data_index = 0;
    if (reader.readHeader(path.string(), header, origin, orientation, version, data_type,
                          data_index) < 0 ||
        header.fields.empty() || static_cast<std::size_t>(header.width) * header.height == 0 ||
        header.point_step == 0) {
      throw InputError(fmt::format("{}: not a PCD file with points (header unreadable or empty)",
                                   path.string()));
    }
  }
  if (reader.read(path.string(), blob) < 0) {
    throw InputError(fmt::format("{}: not a readable PCD file", path.string()));
  }
  std::vector<CloudField> fields;
  for (const auto& f : blob.fields) fields.push_back({f.name, f.offset, f.datatype});
  return cloud_from_fields(blob.data.data(), static_cast<std::size_t>(blob.width) * blob.height,
                           blob.point_step, fields, path.string());
}

}  // namespace

Cloud cloud_from_fields(const std::uint8_t* data, std::size_t count, std::size_t point_step,
                        const std::vector<CloudField>& fields, const std::string& source) {
  auto find = [&](const char* name) -> const CloudField* {
    for (const auto& f : fields) {
      if (f.name == name) return &f;
    }
    return nullptr;
  };
  const auto* fx = find("x");
  const auto* fy = find("y");
  const auto* fz = find("z");
  if (!fx || !fy || !fz) throw InputError(fmt::format("{}: the cloud has no x y z fields", source));
  for (const auto* f : {fx, fy, fz, find("intensity"), find("ring")}) {
    if (f && (f->datatype < pcl::PCLPointField::INT8 || f->datatype > pcl::PCLPointField::FLOAT64 ||
              f->offset >= point_step)) {
      throw InputError(fmt::format("{}: field {} has datatype {} at offset {} (point step {})",
                                   source, f->name, f->datatype, f->offset, point_step));
    }
  }
  const auto* fi = find("intensity");
  const auto* fr = find("ring");
  Cloud cloud;
  cloud.points.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* base = data + i * point_step;
    const Eigen::Vector3d p(read_field(base + fx->offset, fx->datatype),
                            read_field(base + fy->offset, fy->datatype),
                            read_field(base + fz->offset, fz->datatype));
    if (!p.allFinite() || p.squaredNorm() < 1e-12) continue;
    cloud.points.push_back(p);
    if (fi)
      cloud.intensity.push_back(static_cast<float>(read_field(base + fi->offset, fi->datatype)));
    if (fr) {
      cloud.ring.push_back(static_cast<std::uint16_t>(read_field(base + fr->offset, fr->datatype)));
    }
  }
  return cloud;
}

void save_pcd(const Cloud& cloud, const std::filesystem::path& path) {
  pcl::PCLPointCloud2 blob;
  std::uint32_t offset = 0;
  auto add = [&](const char* name, std::uint8_t datatype, std::uint32_t size) {
    pcl::PCLPointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = datatype;
    f.count = 1;
    blob.fields.push_back(f);
    offset += size;
  };
  add("x", pcl::PCLPointField::FLOAT32, 4);
  add("y", pcl::PCLPointField::FLOAT32, 4);
  add("z", pcl::PCLPointField::FLOAT32, 4);
  const bool intensity = cloud.intensity.size() == cloud.points.size();
  const bool ring = cloud.ring.size() == cloud.points.size();
  if (intensity) add("intensity", pcl::PCLPointField::FLOAT32, 4);
  if (ring) add("ring", pcl::PCLPointField::UINT16, 2);
  blob.point_step = offset;
  blob.width = static_cast<std::uint32_t>(cloud.points.size());
  blob.height = 1;
  blob.row_step = blob.point_step * blob.width;
  blob.is_dense = true;
  blob.data.resize(static_cast<std::size_t>(blob.row_step));
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    std::uint8_t* base = blob.data.data() + i * blob.point_step;
    const float xyz[3] = {static_cast<float>(cloud.points[i].x()),
                          static_cast<float>(cloud.points[i].y()),
                          static_cast<float>(cloud.points[i].z())};
    std::memcpy(base, xyz, sizeof xyz);
    if (intensity) std::memcpy(base + 12, &cloud.intensity[i], 4);
    if (ring) std::memcpy(base + (intensity ? 16 : 12), &cloud.ring[i], 2);
  }
  pcl::PCDWriter writer;
  if (writer.writeBinaryCompressed(path.string(), blob) != 0) {
    throw InputError(fmt::format("{}: cannot write", path.string()));
  }
}

Cloud parse_text_cloud(const std::string& text, const std::string& source) {
  Cloud cloud;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  int columns = -1;
  while (std::getline(in, line)) {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    std::vector<double> values;
    double v;
    while (fields >> v) values.push_back(v);
    if (!fields.eof()) {
      throw InputError(
          fmt::format("{}:{}: expected numbers `x y z [intensity]` ({})", source, line_no, line));
    }
    if (values.empty()) continue;
    if (values.size() != 3 && values.size() != 4) {
      throw InputError(
          fmt::format("{}:{}: expected 3 or 4 numbers, found {}", source, line_no, values.size()));
    }
    if (columns >= 0 && static_cast<int>(values.size()) != columns) {
      throw InputError(fmt::format("{}:{}: {} numbers where earlier lines have {}", source, line_no,
                                   values.size(), columns));
    }
    columns = static_cast<int>(values.size());
    const Eigen::Vector3d p(values[0], values[1], values[2]);
    if (!p.allFinite() || p.squaredNorm() < 1e-12) continue;
    cloud.points.push_back(p);
    if (columns == 4) cloud.intensity.push_back(static_cast<float>(values[3]));
  }
  return cloud;
}

Cloud load_cloud(const std::filesystem::path& path) {
  if (path.extension() == ".pcd") return load_pcd(path);
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  return parse_text_cloud(text.str(), path.string());
}

}  // namespace zeus::calibration
