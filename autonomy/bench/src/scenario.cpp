#include "zeus/bench/scenario.hpp"

#include <fmt/format.h>

#include <fstream>

#include "zeus/hal/yaml_reader.hpp"
#include "zeus/sim_world/map.hpp"

namespace zeus::bench {

namespace {

bool is_world_scenario(const YAML::Node& root) {
  const auto route = root["route"];
  return route && route.IsSequence() && route.size() > 0 && route[0].IsSequence();
}

}  // namespace

BenchScenario load_scenario(const std::filesystem::path& path) {
  const std::string file = path.string();
  const auto root = hal::parse_yaml(hal::read_config_file(path), file);
  if (!root.IsMap() || !is_world_scenario(root)) {
    auto route = client::load_route(path);
    auto map = route.map();
    return {std::move(route), std::move(map), false, path};
  }
  const auto map_node = root["map"];
  if (!map_node || !map_node.IsScalar())
    throw hal::ConfigError(hal::place_of(file, root), "map",
                           "missing (a scenario's route is in its map's frame)");
  auto map_path = std::filesystem::path(map_node.as<std::string>());
  if (map_path.is_relative()) map_path = path.parent_path() / map_path;
  const auto map = sim_world::load_map(map_path);
  const hal::YamlList list(file, root["route"], "route");
  if (list.size() < 2) list.fail("needs at least two points");
  // The map's ENU frame: the same LocalCartesian the world places everything with.
  const client::GeoPoint origin{map.origin.lat_deg, map.origin.lon_deg, map.origin.alt_hae_m};
  const client::Route frame({origin, {origin.lat_deg + 1e-4, origin.lon_deg, 0}}, origin,
                            std::nullopt, file);
  std::vector<client::GeoPoint> waypoints;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const hal::YamlList point(file, list.node()[i], list.key_path(i));
    if (point.size() != 2) point.fail("expected [x, y] in metres");
    waypoints.push_back(frame.to_geo({point.number(0), point.number(1)}));
  }
  client::Route route(std::move(waypoints), origin, std::nullopt, file, map_path);
  return {std::move(route), map_path, true, {}};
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
