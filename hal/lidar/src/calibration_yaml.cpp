// ROS velodyne_pointcloud calibration yaml: `lasers:` list of per-laser maps (metres, radians),
// optional `num_lasers` and `distance_resolution`.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

#include "zeus/lidar/calibration.hpp"

namespace zeus::lidar {
namespace {

std::string where(std::string_view source, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  std::ostringstream out;
  out << source << ':' << mark.line + 1 << ':' << mark.column + 1;
  return out.str();
}

double read_double(std::string_view source, const YAML::Node& map, const char* key, double fallback,
                   bool required = false) {
  const YAML::Node value = map[key];
  if (!value) {
    if (required) throw CalibrationError(where(source, map) + ": missing field '" + key + "'");
    return fallback;
  }
  double parsed = 0.0;
  try {
    parsed = value.as<double>();
  } catch (const YAML::Exception&) {
    throw CalibrationError(where(source, value) + ": field '" + key + "' is not a number (" +
                           value.Scalar() + ")");
  }
  if (!std::isfinite(parsed))
    throw CalibrationError(where(source, value) + ": field '" + key + "' is not finite (" +
                           value.Scalar() + ")");
  return parsed;
}

int read_int(std::string_view source, const YAML::Node& map, const char* key, int fallback,
             bool required = false) {
  const double value = read_double(source, map, key, fallback, required);
  if (value != std::floor(value) || std::fabs(value) > 1e6)
    throw CalibrationError(where(source, map[key]) + ": field '" + key + "' is not an integer (" +
                           map[key].Scalar() + ")");
  return static_cast<int>(value);
}

LaserCorrection read_laser(std::string_view source, const YAML::Node& node) {
  if (!node.IsMap()) throw CalibrationError(where(source, node) + ": laser entry is not a map");
  LaserCorrection laser;
  laser.laser_id = read_int(source, node, "laser_id", 0, true);
  laser.rot_correction_rad = read_double(source, node, "rot_correction", 0.0);
  laser.vert_correction_rad = read_double(source, node, "vert_correction", 0.0, true);
  laser.dist_correction_m = read_double(source, node, "dist_correction", 0.0);
  laser.dist_correction_x_m = read_double(source, node, "dist_correction_x", 0.0);
  laser.dist_correction_y_m = read_double(source, node, "dist_correction_y", 0.0);
  laser.vert_offset_m = read_double(source, node, "vert_offset_correction", 0.0);
  laser.horiz_offset_m = read_double(source, node, "horiz_offset_correction", 0.0);
  laser.focal_distance_m = read_double(source, node, "focal_distance", 0.0);
  laser.focal_slope = read_double(source, node, "focal_slope", 0.0);
  laser.min_intensity = read_int(source, node, "min_intensity", 0);
  laser.max_intensity = read_int(source, node, "max_intensity", 255);
  if (const YAML::Node two_pt = node["two_pt_correction_available"]) {
    try {
      laser.two_pt_correction_available = two_pt.as<bool>();
    } catch (const YAML::Exception&) {
      throw CalibrationError(where(source, two_pt) +
                             ": field 'two_pt_correction_available' is not a bool (" +
                             two_pt.Scalar() + ")");
    }
  }
  if (std::fabs(laser.vert_correction_rad) >= M_PI / 2)
    throw CalibrationError(where(source, node["vert_correction"]) +
                           ": field 'vert_correction' is not an elevation in radians (" +
                           node["vert_correction"].Scalar() + ")");
  if (laser.min_intensity < 0 || laser.max_intensity > 255 ||
      laser.min_intensity > laser.max_intensity)
    throw CalibrationError(where(source, node) + ": min/max_intensity out of 0..255 (" +
                           std::to_string(laser.min_intensity) + ", " +
                           std::to_string(laser.max_intensity) + ")");
  return laser;
}

}  // namespace

Calibration parse_calibration_yaml(std::string_view text, std::string_view source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::ParserException& e) {
    std::ostringstream out;
    out << source_name << ':' << e.mark.line + 1 << ':' << e.mark.column + 1 << ": " << e.msg;
    throw CalibrationError(out.str());
  }
  if (!root.IsMap()) throw CalibrationError(std::string(source_name) + ": not a yaml map");
  Calibration calibration;
  calibration.source = std::string(source_name);
  calibration.distance_resolution_m = read_double(source_name, root, "distance_resolution", 0.002);
  if (calibration.distance_resolution_m <= 0.0 || calibration.distance_resolution_m > 0.1)
    throw CalibrationError(where(source_name, root["distance_resolution"]) +
                           ": field 'distance_resolution' out of (0, 0.1] m (" +
                           root["distance_resolution"].Scalar() + ")");
  const YAML::Node lasers = root["lasers"];
  if (!lasers || !lasers.IsSequence() || lasers.size() == 0)
    throw CalibrationError(where(source_name, root) + ": missing or empty 'lasers' list");
  std::vector<LaserCorrection> parsed;
  std::set<int> seen;
  for (const YAML::Node& node : lasers) {
    LaserCorrection laser = read_laser(source_name, node);
    if (laser.laser_id < 0 || laser.laser_id >= static_cast<int>(lasers.size()))
      throw CalibrationError(where(source_name, node["laser_id"]) + ": field 'laser_id' " +
                             "outside 0.." + std::to_string(lasers.size() - 1) + " (" +
                             std::to_string(laser.laser_id) + ")");
    if (!seen.insert(laser.laser_id).second)
      throw CalibrationError(where(source_name, node["laser_id"]) + ": duplicate laser_id (" +
                             std::to_string(laser.laser_id) + ")");
    parsed.push_back(laser);
  }
  if (const YAML::Node count = root["num_lasers"]) {
    const int expected = read_int(source_name, root, "num_lasers", 0);
    if (expected != static_cast<int>(parsed.size()))
      throw CalibrationError(where(source_name, count) + ": field 'num_lasers' is " +
                             std::to_string(expected) + " but 'lasers' lists " +
                             std::to_string(parsed.size()));
  }
  calibration.lasers.resize(parsed.size());
  for (const LaserCorrection& laser : parsed) calibration.lasers[laser.laser_id] = laser;
  return calibration;
}

std::string to_yaml(const Calibration& calibration) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "distance_resolution" << YAML::Value << calibration.distance_resolution_m;
  out << YAML::Key << "num_lasers" << YAML::Value << calibration.lasers.size();
  out << YAML::Key << "lasers" << YAML::Value << YAML::BeginSeq;
  for (const LaserCorrection& laser : calibration.lasers) {
    out << YAML::BeginMap;
    out << YAML::Key << "laser_id" << YAML::Value << laser.laser_id;
    out << YAML::Key << "rot_correction" << YAML::Value << laser.rot_correction_rad;
    out << YAML::Key << "vert_correction" << YAML::Value << laser.vert_correction_rad;
    out << YAML::Key << "dist_correction" << YAML::Value << laser.dist_correction_m;
    out << YAML::Key << "two_pt_correction_available" << YAML::Value
        << laser.two_pt_correction_available;
    out << YAML::Key << "dist_correction_x" << YAML::Value << laser.dist_correction_x_m;
    out << YAML::Key << "dist_correction_y" << YAML::Value << laser.dist_correction_y_m;
    out << YAML::Key << "vert_offset_correction" << YAML::Value << laser.vert_offset_m;
    out << YAML::Key << "horiz_offset_correction" << YAML::Value << laser.horiz_offset_m;
    out << YAML::Key << "focal_distance" << YAML::Value << laser.focal_distance_m;
    out << YAML::Key << "focal_slope" << YAML::Value << laser.focal_slope;
    out << YAML::Key << "min_intensity" << YAML::Value << laser.min_intensity;
    out << YAML::Key << "max_intensity" << YAML::Value << laser.max_intensity;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace zeus::lidar
