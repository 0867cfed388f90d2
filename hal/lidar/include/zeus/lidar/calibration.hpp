// Per-laser Velodyne corrections, loaded from the ROS yaml format or Velodyne's db.xml.
// Everything inside is SI: metres and radians (db.xml's centimetres and degrees are converted).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "zeus/hal/config_error.hpp"
#include "zeus/lidar/model.hpp"

namespace zeus::lidar {

// Thrown on a malformed calibration; what() names "file:line:col: key: problem (value)".
class CalibrationError : public hal::ConfigError {
 public:
  using hal::ConfigError::ConfigError;
  explicit CalibrationError(const hal::ConfigError& e) : hal::ConfigError(e) {}
  // (A problem with no place in a file, a model without builtin tables, takes the inherited
  // constructor from the problem text alone.)
};

struct LaserCorrection {
  int laser_id = 0;
  double rot_correction_rad = 0.0;   // azimuth offset of this laser
  double vert_correction_rad = 0.0;  // elevation
  double dist_correction_m = 0.0;    // added to every range
  // Two-point correction (HDL-64E): range offsets measured at 2.4/1.93 m and 25.04 m in x/y.
  bool two_pt_correction_available = false;
  double dist_correction_x_m = 0.0;
  double dist_correction_y_m = 0.0;
  double vert_offset_m = 0.0;   // laser's height above the sensor origin
  double horiz_offset_m = 0.0;  // laser's sideways offset
  // Intensity compensation (HDL-64E): 0 disables it.
  double focal_distance_m = 0.0;
  double focal_slope = 0.0;
  int min_intensity = 0;
  int max_intensity = 255;
};

struct Calibration {
  std::string source;                    // file it came from, or "builtin:<model>"
  double distance_resolution_m = 0.002;  // metres per raw distance count
  std::vector<LaserCorrection> lasers;   // indexed by laser_id

  // Ring of each laser: its rank by elevation, 0 = lowest beam (what PointCloud2 users expect).
  std::vector<std::uint16_t> rings() const;
  // Keeps the first `count` lasers (db.xml files always list 64; an HDL-32E uses 32).
  void truncate(std::size_t count);
};

// Why `calibration` cannot be this model's (fewer lasers, or more lasers in use than the model
// has: an HDL-32E or HDL-64E file on a VLP-16), or nullopt if it fits. Unused trailing entries
// (a db.xml's zeroed lasers 32..63 for an HDL-32E) fit.
std::optional<std::string> calibration_misfit(const Calibration& calibration, Model model);

// Picks the parser by extension: .yaml/.yml (ROS velodyne_pointcloud) or .xml (db.xml).
Calibration load_calibration(const std::filesystem::path& path);
Calibration parse_calibration_yaml(std::string_view text, std::string_view source_name);
Calibration parse_calibration_db_xml(std::string_view text, std::string_view source_name);
// Writes the ROS yaml format (parse_calibration_yaml reads it back exactly).
std::string to_yaml(const Calibration& calibration);
// Nominal datasheet elevations for models whose lasers need no per-unit correction
// (VLP-16, HDL-32E); throws CalibrationError for models that do (VLP-32C, HDL-64E).
Calibration builtin_calibration(Model model);

}  // namespace zeus::lidar
