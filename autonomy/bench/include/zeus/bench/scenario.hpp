// The route a bench drives, from either kind of file --scenario takes:
//  - a route file (zeus/client/route.hpp: lat/lon waypoints, optional map and origin), or
//  - a world-simulator scenario (docs/sim.md: `map:` and `route:` as [x, y] metres in the map's
//    ENU frame); only `map` and `route` are read here, the world simulator reads the rest.
// The client always gets a route file: for a scenario, one written into the run directory.
#pragma once

#include <filesystem>
#include <optional>

#include "zeus/client/route.hpp"

namespace zeus::bench {

struct BenchScenario {
  client::Route route;
  std::optional<std::filesystem::path> map;
  bool world_scenario = false;
  std::filesystem::path route_file;  // what the route follower reads
};

// Throws hal::ConfigError (file:line:col: key: problem) or sim_world::MapError.
BenchScenario load_scenario(const std::filesystem::path& path);
// Writes the route as a route file (lat/lon waypoints, origin, map) for the client.
void write_route_file(const client::Route& route, const std::filesystem::path& out);

}  // namespace zeus::bench
