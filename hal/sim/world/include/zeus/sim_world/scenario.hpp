// A scenario: the map, where the ego car starts, the route a client is asked to drive, the
// actors and their scripts, light timings, speed zones, sensor noise, the judge's envelope and
// timed faults. Read from YAML with hal's strict reader (file:line:col: key: problem); the
// format is documented in docs/sim.md ("The scenario file").
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "zeus/sim_world/geometry.hpp"
#include "zeus/sim_world/map.hpp"
#include "zeus/sim_world/world.hpp"

namespace zeus::sim_world {

struct StartPose {
  double x = 0, y = 0, yaw_rad = 0, speed_mps = 0;
  std::string gear = "park";
};

enum class ActorKind : std::uint8_t { kPedestrian, kDeer, kCar, kBox, kParkedCar };

struct ActorSpec {
  ActorKind kind = ActorKind::kBox;
  std::string name;
  std::vector<Vec2> path;  // moving kinds
  double speed_mps = 0;
  double start_s = 0;
  double trigger_distance_m = 0;
  bool loop = false;
  Vec2 position;  // box, parked car
  double yaw_rad = 0;
  Vec3 size{1, 1, 1};
};

struct LightOverride {
  std::int64_t node = 0;
  std::optional<double> green_s, yellow_s, red_s, offset_s;
  std::optional<LightMode> mode;
};

// An axis-aligned rectangle with a posted limit (in addition to the map's maxspeed tags).
struct SpeedZone {
  Vec2 from, to;
  double limit_mps = 0;
  bool contains(Vec2 p) const;
};

struct GnssNoise {
  double rtk_sigma_m = 0.02, float_sigma_m = 0.3, single_sigma_m = 1.5;
  Vec2 bias_m{0.7, 0.9};             // the drifting bias's scale outside RTK (per axis)
  double bias_tau_s = 300;           // its correlation time
  double float_after_outage_s = 5;   // float this long after a fix returns ...
  double single_after_outage_s = 3;  // ... after single point this long
};

struct SensorNoise {
  double lidar_range_sigma_m = 0.02;
  double lidar_dropout = 0.001;
  double camera_sigma = 2.0;
  GnssNoise gnss;
};

// What the judge scores against.
struct JudgeEnvelope {
  double lane_half_width_m = 1.75;  // lane half-width when the map gives none
  double car_half_width_m = 0.9;    // a wheel crosses the line when |offset| + this > half
  double stop_speed_mps = 0.1;      // below this the car has stopped
  double stop_zone_m = 15;          // a stop counts for a line this far ahead
  double max_accel_mps2 = 3.0;
  double max_decel_mps2 = 5.0;
  double max_jerk_mps3 = 5.0;
  double max_lateral_accel_mps2 = 3.0;
  double speed_tolerance_mps = 0.0;  // over the limit by more than this is a violation
  double yield_distance_m = 10;      // a pedestrian in the car's path closer than this
  double car_front_m = 3.7;          // rear axle to front bumper
  double car_rear_m = 1.0;           // rear axle to rear bumper
};

enum class FaultKind : std::uint8_t {
  kSensorStop,
  kGnssOutage,
  kGnssJump,
  kCanFeedbackStop,
  kDriverOverride,
};
const char* to_string(FaultKind kind);

struct FaultSpec {
  double t_s = 0;
  FaultKind kind = FaultKind::kSensorStop;
  double duration_s = 0;  // 0: for good
  std::string sensor;     // sensor_stop: lidar, camera, gnss
  Vec2 offset_m;          // gnss_jump
  double steer_torque_nm = 0, accel_pedal_pct = 0, brake_pedal_pct = 0;  // driver_override
  bool active(double t) const { return t >= t_s && (duration_s <= 0 || t < t_s + duration_s); }
};

struct Scenario {
  std::filesystem::path file;
  std::filesystem::path map_path;
  std::optional<std::filesystem::path> rig_path;
  std::uint64_t seed = 1;
  StartPose start;
  std::vector<Vec2> route;
  std::vector<ActorSpec> actors;
  std::vector<LightOverride> lights;
  std::vector<SpeedZone> speed_zones;
  SensorNoise noise;
  JudgeEnvelope judge;
  std::vector<FaultSpec> faults;
};

// Throws hal::ConfigError (file:line:col: key: problem) on bad input; the map is not read.
Scenario load_scenario(const std::filesystem::path& path);
Scenario parse_scenario(const std::string& yaml, const std::filesystem::path& file);

// The map with the scenario's light overrides applied (MapError/ConfigError on bad input).
Map scenario_map(const Scenario& scenario);
// The world: the map's furniture and the scenario's actors.
World build_world(const Scenario& scenario, Map map);
// The posted limit at p: the tightest speed zone containing p, else the map's; 0 = none.
double speed_limit_at(const Scenario& scenario, const Map& map, Vec2 p);

}  // namespace zeus::sim_world
