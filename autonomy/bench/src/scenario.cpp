#include "zeus/bench/scenario.hpp"

#include <fmt/format.h>

#include <fstream>

#include "zeus/hal/yaml_reader.hpp"
#include "zeus/sim_world/map.hpp"
#include "zeus/sim_world/rig.hpp"
#include "zeus/sim_world/scenario.hpp"

namespace zeus::bench {

namespace {

// A client route file lists its waypoints as {lat, lon} maps; a scenario as [x, y] pairs.
void refuse_route_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  const auto root = hal::parse_yaml(hal::read_config_file(path), file);
  if (!root.IsMap()) return;
  const auto route = root["route"];
  if (!route || !route.IsSequence() || route.size() == 0 || !route[0].IsMap()) return;
  throw hal::ConfigError(
      hal::place_of(file, route), "route",
      "this is a route file (lat/lon waypoints); the bench now runs the world simulator, "
      "zeus-sim, and --scenario takes its scenario (docs/sim.md: map, start pose, route as "
      "[x, y] metres in the map's frame, actors, faults), e.g. "
      "hal/sim/world/data/scenarios/default.yaml");
}

BenchRig rig_of(const std::optional<std::filesystem::path>& file) {
  BenchRig out;
  const sim_world::SensorRig rig = file ? sim_world::load_rig(*file) : sim_world::default_rig();
  out.file = file;
  // zeusd's config spells the model as the rig file does.
  for (const char* name : {"vlp16", "vlp32c", "hdl32e", "hdl64e_s2", "hdl64e_s3"}) {
    if (lidar::parse_model(name) == rig.lidar.model) out.lidar_model = name;
  }
  out.lidar_rate_hz = rig.lidar.rpm / 60.0;
  out.camera_rate_hz = rig.camera.rate_hz;
  const auto rows = [](const sim_world::Pose& pose) {
    BenchRig::Matrix m{};
    const double t[3] = {pose.t.x, pose.t.y, pose.t.z};
    for (std::size_t r = 0; r < 3; ++r) {
      for (std::size_t c = 0; c < 3; ++c) m[r][c] = pose.r[r][c];
      m[r][3] = t[r];
    }
    m[3] = {0.0, 0.0, 0.0, 1.0};
    return m;
  };
  out.vehicle_from_lidar = rows(rig.lidar.vehicle_from_lidar);
  out.vehicle_from_camera = rows(rig.camera.rig.vehicle_from_camera);
  sim_world::Pose antenna;  // unrotated: a GNSS fix has no orientation of its own
  antenna.t = rig.gnss_antenna;
  out.vehicle_from_gnss = rows(antenna);
  if (file) {  // checked by load_rig; zeusd's driver reads the same calibration file
    const auto root = hal::parse_yaml(hal::read_config_file(*file), file->string());
    if (const auto c = root["lidar"]["calibration"]) {
      std::filesystem::path calibration = c.as<std::string>();
      if (calibration.is_relative()) calibration = file->parent_path() / calibration;
      out.lidar_calibration = std::filesystem::weakly_canonical(calibration);
    }
  }
  return out;
}

}  // namespace

BenchScenario load_scenario(const std::filesystem::path& path,
                            const std::filesystem::path& rig_override) {
  refuse_route_file(path);
  const sim_world::Scenario scenario = sim_world::load_scenario(path);
  const sim_world::Map map = sim_world::scenario_map(scenario);
  const std::string file = path.string();
  if (scenario.route.size() < 2)
    throw hal::ConfigError(hal::ConfigPlace{file}, "route",
                           "the bench needs a route of at least two points for its client");
  // The map's ENU frame: the same LocalCartesian the world places everything with.
  const client::GeoPoint origin{map.origin.lat_deg, map.origin.lon_deg, map.origin.alt_hae_m};
  const client::Route frame({origin, {origin.lat_deg + 1e-4, origin.lon_deg, 0}}, origin,
                            std::nullopt, file);
  std::vector<client::GeoPoint> waypoints;
  for (const auto& p : scenario.route) waypoints.push_back(frame.to_geo({p.x, p.y}));
  client::Route route(std::move(waypoints), origin, std::nullopt, file, scenario.map_path);
  std::optional<std::filesystem::path> rig;
  if (!rig_override.empty())
    rig = rig_override;
  else if (scenario.rig_path)
    rig = *scenario.rig_path;
  return {path, std::move(route), scenario.map_path, rig_of(rig)};
}

void write_route_file(const client::Route& route, const std::filesystem::path& out) {
  std::ofstream f(out);
  const auto o = route.origin();
  f << fmt::format("# Written by zeus-bench from {}\n", route.source());
  if (route.map()) f << fmt::format("map: {}\n", std::filesystem::absolute(*route.map()).string());
  f << fmt::format("origin: {{lat: {:.9f}, lon: {:.9f}, alt: {:.3f}}}\n", o.lat_deg, o.lon_deg,
                   o.alt_m);
  if (route.speed_mps()) f << fmt::format("speed_mps: {}\n", *route.speed_mps());
  f << "route:\n";
  for (const auto& w : route.waypoints())
    f << fmt::format("  - {{lat: {:.9f}, lon: {:.9f}}}\n", w.lat_deg, w.lon_deg);
}

}  // namespace zeus::bench
