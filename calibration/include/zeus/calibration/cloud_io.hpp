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

// By extension: .pcd through PCL, anything else as text. Throws InputError with file:line.
Cloud load_cloud(const std::filesystem::path& path);
Cloud parse_text_cloud(const std::string& text, const std::string& source);

}  // namespace zeus::calibration
