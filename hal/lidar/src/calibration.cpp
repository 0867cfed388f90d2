#include "zeus/lidar/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "zeus/hal/yaml_reader.hpp"

namespace zeus::lidar {

std::vector<std::uint16_t> Calibration::rings() const {
  std::vector<std::size_t> order(lasers.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return lasers[a].vert_correction_rad < lasers[b].vert_correction_rad;
  });
  std::vector<std::uint16_t> ring(lasers.size());
  for (std::size_t rank = 0; rank < order.size(); ++rank)
    ring[order[rank]] = static_cast<std::uint16_t>(rank);
  return ring;
}

void Calibration::truncate(std::size_t count) {
  if (lasers.size() > count) lasers.resize(count);
}

Calibration load_calibration(const std::filesystem::path& path) {
  std::string text;
  try {
    text = hal::read_config_file(path);
  } catch (const hal::ConfigError& e) {
    throw CalibrationError(e);
  }
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".xml") return parse_calibration_db_xml(text, path.string());
  if (ext == ".yaml" || ext == ".yml") return parse_calibration_yaml(text, path.string());
  throw CalibrationError(
      {path.string()}, "",
      "unknown calibration extension '" + ext + "' (expected .yaml, .yml or .xml)");
}

Calibration builtin_calibration(Model model) {
  Calibration calibration;
  calibration.source = "builtin:" + std::string(to_string(model));
  const double deg = M_PI / 180.0;
  if (model == Model::kVlp16) {
    // Lasers alternate -15, 1, -13, 3, ... 13, 15 degrees.
    for (int id = 0; id < 16; ++id) {
      LaserCorrection laser;
      laser.laser_id = id;
      laser.vert_correction_rad = ((id % 2 == 0) ? -15.0 + id : id) * deg;
      calibration.lasers.push_back(laser);
    }
    return calibration;
  }
  if (model == Model::kHdl32e) {
    // Elevations -92/3 .. +32/3 degrees in 4/3 degree steps; even ids take the lower half.
    for (int id = 0; id < 32; ++id) {
      LaserCorrection laser;
      laser.laser_id = id;
      const int step = id / 2 + (id % 2) * 16;
      laser.vert_correction_rad = ((-92.0 + 4.0 * step) / 3.0) * deg;
      calibration.lasers.push_back(laser);
    }
    return calibration;
  }
  throw CalibrationError("builtin:" + std::string(to_string(model)) +
                         ": this model needs its unit's calibration file (db.xml or yaml)");
}

}  // namespace zeus::lidar
