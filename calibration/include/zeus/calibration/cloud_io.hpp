// Point clouds for calibration: PCD (ASCII, binary, binary_compressed, through PCL) or plain
// text with `x y z [intensity]` per line. Points that are not finite are dropped.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace zeus::calibration {

struct Cloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<float> intensity;     // empty when the file has none
  std::vector<std::uint16_t> ring;  // scan line of each point; empty when the file has none
  bool has_ring() const { return !ring.empty(); }
};

// A field of a packed point record (PCL's and sensor_msgs/PointField's datatype codes: 1 int8
// ... 7 float32, 8 float64).
struct CloudField {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;
};

// `count` packed records of `point_step` bytes (a PCD blob, a PointCloud2 message): x y z and,
// when present, intensity and ring. `source` names the data in errors.
Cloud cloud_from_fields(const std::uint8_t* data, std::size_t count, std::size_t point_step,
                        const std::vector<CloudField>& fields, const std::string& source);
// Binary-compressed PCD with x y z [intensity] [ring], as PCL writes it.
void save_pcd(const Cloud& cloud, const std::filesystem::path& path);

// By extension: .pcd through PCL, anything else as text. Throws InputError with file:line.
Cloud load_cloud(const std::filesystem::path& path);
Cloud parse_text_cloud(const std::string& text, const std::string& source);

}  // namespace zeus::calibration
