// ROS velodyne_pointcloud calibration yaml: `lasers:` list of per-laser maps (metres, radians),
// optional `num_lasers` and `distance_resolution`.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <string>

#include "zeus/hal/yaml_reader.hpp"
#include "zeus/lidar/calibration.hpp"

namespace zeus::lidar {
namespace {

using hal::YamlList;
using hal::YamlMap;

double required_number(YamlMap& map, const char* key) {
  map.require(key);
  double value = 0.0;
  map.number(key, value);
  return value;
}

LaserCorrection read_laser(YamlMap& node) {
  LaserCorrection laser;
  node.require("laser_id");
  node.integer("laser_id", laser.laser_id);
  node.number("rot_correction", laser.rot_correction_rad);
  laser.vert_correction_rad = required_number(node, "vert_correction");
  node.number("dist_correction", laser.dist_correction_m);
  node.number("dist_correction_x", laser.dist_correction_x_m);
  node.number("dist_correction_y", laser.dist_correction_y_m);
  node.number("vert_offset_correction", laser.vert_offset_m);
  node.number("horiz_offset_correction", laser.horiz_offset_m);
  node.number("focal_distance", laser.focal_distance_m);
  node.number("focal_slope", laser.focal_slope);
  node.integer("min_intensity", laser.min_intensity);
  node.integer("max_intensity", laser.max_intensity);
  node.flag("two_pt_correction_available", laser.two_pt_correction_available);
  node.finish();
  if (std::fabs(laser.vert_correction_rad) >= M_PI / 2)
    node.fail("vert_correction", "not an elevation in radians");
  if (laser.min_intensity < 0 || laser.max_intensity > 255 ||
      laser.min_intensity > laser.max_intensity) {
    throw hal::ConfigError(
        hal::place_of(node.file(), node.node()), node.key_path("min_intensity"),
        "min_intensity/max_intensity outside 0..255",
        std::to_string(laser.min_intensity) + ", " + std::to_string(laser.max_intensity));
  }
  return laser;
}

Calibration parse(std::string_view text, const std::string& source) {
  YamlMap root(source, hal::parse_yaml(text, source), "");
  Calibration calibration;
  calibration.source = source;
  if (root.number("distance_resolution", calibration.distance_resolution_m) &&
      (calibration.distance_resolution_m <= 0.0 || calibration.distance_resolution_m > 0.1)) {
    root.fail("distance_resolution", "outside (0, 0.1] m");
  }
  root.require("lasers", "the list of per-laser corrections");
  const YamlList lasers = *root.list("lasers");
  if (lasers.size() == 0) lasers.fail("empty (a calibration lists at least one laser)");
  std::vector<LaserCorrection> parsed;
  std::set<int> seen;
  for (std::size_t i = 0; i < lasers.size(); ++i) {
    YamlMap node = lasers.map(i);
    LaserCorrection laser = read_laser(node);
    if (laser.laser_id < 0 || laser.laser_id >= static_cast<int>(lasers.size()))
      node.fail("laser_id", "outside 0.." + std::to_string(lasers.size() - 1));
    if (!seen.insert(laser.laser_id).second) node.fail("laser_id", "used twice");
    parsed.push_back(laser);
  }
  int expected = 0;
  if (root.integer("num_lasers", expected) && expected != static_cast<int>(parsed.size())) {
    root.fail("num_lasers",
              "does not match the " + std::to_string(parsed.size()) + " entries of 'lasers'");
  }
  root.finish();
  calibration.lasers.resize(parsed.size());
  for (const LaserCorrection& laser : parsed) calibration.lasers[laser.laser_id] = laser;
  return calibration;
}

}  // namespace

Calibration parse_calibration_yaml(std::string_view text, std::string_view source_name) {
  try {
    return parse(text, std::string(source_name));
  } catch (const hal::ConfigError& e) {
    throw CalibrationError(e);
  }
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
