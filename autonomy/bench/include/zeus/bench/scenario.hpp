// What the bench needs to know of the zeus-sim scenario it runs (docs/sim.md): the whole file is
// checked by the world simulator's own reader before anything starts, then the bench keeps the
// route (in the map's ENU frame, the frame zeus-sim's ground truth is in) for the client and
// the live view, the map for the plot, and the sensor rig's LIDAR and camera for zeusd's
// drivers. A route file of the client library (lat/lon waypoints) is refused, saying what to
// use instead: the bench drives in zeus-sim's world, which a bare route does not describe.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>

#include "zeus/client/route.hpp"

namespace zeus::bench {

// The sensors zeusd's drivers are set up for.
struct BenchRig {
  std::optional<std::filesystem::path> file;  // the rig zeus-sim is given (none: built in)
  std::string lidar_model = "vlp16";          // zeusd's lidar driver `model:`
  std::optional<std::filesystem::path> lidar_calibration;
  double lidar_rate_hz = 10;  // rpm / 60
  double camera_rate_hz = 15;
  // Where the simulator mounts the sensors on the car (T_vehicle_lidar, T_vehicle_camera with
  // the camera's optical frame, T_vehicle_gnss: the antenna, unrotated), 4x4 row-major: zeusd
  // publishes them on rt/tf_static.
  using Matrix = std::array<std::array<double, 4>, 4>;
  Matrix vehicle_from_lidar{};
  Matrix vehicle_from_camera{};
  Matrix vehicle_from_gnss{};
};

struct BenchScenario {
  std::filesystem::path file;  // what zeus-sim runs
  client::Route route;         // its route, origin at its map's
  std::filesystem::path map;
  BenchRig rig;
};

// `rig_override`: --rig (empty: the scenario's `rig:`, else zeus-sim's built-in rig).
// Throws hal::ConfigError (file:line:col: key: problem), sim_world::MapError or
// lidar::CalibrationError.
BenchScenario load_scenario(const std::filesystem::path& scenario,
                            const std::filesystem::path& rig_override = {});
// Writes the route as a route file (lat/lon waypoints, origin, map) for the client.
void write_route_file(const client::Route& route, const std::filesystem::path& out);

}  // namespace zeus::bench
