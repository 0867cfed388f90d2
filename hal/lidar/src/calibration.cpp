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

namespace {

// A db.xml lists 64 lasers whatever the model; the ones an HDL-32E lacks are all zero.
bool unused(const LaserCorrection& c) {
  return c.rot_correction_rad == 0.0 && c.vert_correction_rad == 0.0 &&
         c.dist_correction_m == 0.0 && c.dist_correction_x_m == 0.0 &&
         c.dist_correction_y_m == 0.0 && c.vert_offset_m == 0.0 && c.horiz_offset_m == 0.0 &&
         c.focal_distance_m == 0.0 && c.focal_slope == 0.0;
}

}  // namespace

std::optional<std::string> calibration_misfit(const Calibration& calibration, Model model) {
  const auto needed = static_cast<std::size_t>(timing(model).lasers);
  const std::size_t have = calibration.lasers.size();
  const std::string name = calibration.source + ": ";
  const std::string lasers = std::to_string(needed) + " lasers";
  if (have < needed)
    return name + std::string(to_string(model)) + " has " + lasers + ", the calibration " +
           std::to_string(have);
  for (std::size_t id = needed; id < have; ++id)
    if (!unused(calibration.lasers[id]))
      return name + "calibrates " + std::to_string(have) + " lasers (laser " + std::to_string(id) +
             " is in use), a " + std::string(to_string(model)) + " has " + lasers +
             ": a calibration of another model";
  return std::nullopt;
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
    // Lasers alternate -15, 1, -13, 3, ... 13, 15 degrees. Each sits off the optical centre
    // by the manual's vertical correction (VLP-16 manual, laser firing table), in mm: 11.2 for
    // the lowest beam down to -11.2 for the highest.
    constexpr double kVerticalOffsetMm[16] = {11.2, -0.7, 9.7, -2.2, 8.1, -3.7, 6.6, -5.1,
                                              5.1,  -6.6, 3.7, -8.1, 2.2, -9.7, 0.7, -11.2};
    for (int id = 0; id < 16; ++id) {
      LaserCorrection laser;
      laser.laser_id = id;
      laser.vert_correction_rad = ((id % 2 == 0) ? -15.0 + id : id) * deg;
      laser.vert_offset_m = kVerticalOffsetMm[id] * 1e-3;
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
