#include "cloud_writers.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "zeus/lidar/pcl_conversion.hpp"

namespace zeus::lidar::tool {
namespace {

void write_csv(const PointCloud& cloud, const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot write: " + std::strerror(errno));
  out << "x,y,z,intensity,ring,time,return_type,laser_id\n";
  char line[160];
  for (const LidarPoint& p : cloud.points) {
    std::snprintf(line, sizeof line, "%.4f,%.4f,%.4f,%.1f,%u,%.7f,%u,%u\n", p.x, p.y, p.z,
                  p.intensity, p.ring, p.time_s, p.return_type, p.laser_id);
    out << line;
  }
  out.flush();
  if (!out) throw std::runtime_error(path.string() + ": write failed: " + std::strerror(errno));
}

}  // namespace

const char* extension(CloudFormat format) {
  switch (format) {
    case CloudFormat::kPcd:
      return ".pcd";
    case CloudFormat::kPly:
      return ".ply";
    case CloudFormat::kCsv:
      return ".csv";
    case CloudFormat::kJson:
      return ".json";
  }
  return "";
}

void write_cloud(const PointCloud& cloud, CloudFormat format, const std::filesystem::path& path) {
  if (format == CloudFormat::kCsv) return write_csv(cloud, path);
  const pcl::PointCloud<PointXYZIRT> points = to_pcl(cloud, "velodyne");
  int status = -1;
  try {
    if (format == CloudFormat::kPcd) {
      status = pcl::io::savePCDFileBinary(path.string(), points);
    } else if (format == CloudFormat::kPly) {
      status = pcl::io::savePLYFileBinary(path.string(), points);
    }
  } catch (const std::exception& e) {  // PCL throws when it cannot open the file
    throw std::runtime_error(path.string() + ": cannot write: " + e.what());
  }
  if (status != 0) throw std::runtime_error(path.string() + ": cannot write the point cloud");
}

nlohmann::json cloud_summary(const PointCloud& cloud) {
  return {{"sequence", cloud.sequence},
          {"stamp_ns", cloud.stamp_ns},
          {"time_source", to_string(cloud.time_source)},
          {"model", std::string(to_string(cloud.model))},
          {"return_mode", std::string(to_string(cloud.return_mode))},
          {"points", cloud.points.size()},
          {"packets", cloud.packets},
          {"lost_packets", cloud.lost_packets}};
}

}  // namespace zeus::lidar::tool
