// What the process knows before it moves: the map and route from the scenario file, the car's
// sensor rig, the A* route smoothed into the local path, and the map's stop lines and signals
// placed along that path. Also the per-cycle pieces that need no I/O: the traffic-light state
// read from a camera image at the lamp positions the map gives, and the obstacles in the path.
#pragma once

#include <Eigen/Core>
#include <deque>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "zeus/hal/config_error.hpp"
#include "zeus/reference/common/path.hpp"
#include "zeus/reference/planning/velocity_planner.hpp"
#include "zeus/sim_world/map.hpp"
#include "zeus/sim_world/rig.hpp"
#include "zeus/sim_world/scenario.hpp"
#include "zeus/sim_world/world.hpp"

namespace zeus::reference::process {

// A stop line or signal the path crosses, in the path's arc length.
struct PathStop {
  std::int64_t node = 0;
  sim_world::StopControl control = sim_world::StopControl::kStopSign;
  double s_line = 0;                 // where the path crosses the line
  std::optional<std::size_t> light;  // index into Map::lights (traffic lights)
};

struct Mission {
  sim_world::Scenario scenario;
  sim_world::Map map;
  sim_world::SensorRig rig;
  Path path;
  std::vector<PathStop> stops;
};

// A scenario whose route cannot be driven (fewer than two waypoints, or no route through the
// map, with the planner's reason). A start-up error like a bad file, told apart because the
// process then leaves the car standing and exits 1, not 2.
class MissionError : public hal::ConfigError {
 public:
  using hal::ConfigError::ConfigError;
};

// Throws hal::ConfigError for a bad scenario, map or rig; MissionError when the route cannot be
// driven.
Mission load_mission(const std::filesystem::path& scenario,
                     const std::optional<std::filesystem::path>& rig);

// The signal state seen in one image: which lamp of the head is lit (kDark: none, or the head
// is out of view / too small to read).
struct LightReading {
  sim_world::LightColour colour = sim_world::LightColour::kDark;
  bool in_view = false;
};
LightReading read_light(const cv::Mat& bgr, const sim_world::SensorRig& rig,
                        const sim_world::TrafficLightSpec& light, double x, double y, double yaw);

// The last readings of one signal and what they mean: timed colours, or flashing red / yellow
// from the duty cycle (lit and dark both seen within the window, no other colour).
// A head right above its stop line leaves the camera's view a few metres before the line; from
// then on the colour is carried forward from the last phase change seen with the signal plan's
// durations (the map's, with the scenario's overrides), on GNSS time.
class LightHistory {
 public:
  enum class Meaning { kGo, kStop, kFlashingRed, kFlashingYellow, kUnknown };
  void add(double t, LightReading reading);
  // Each reading also updates the flashing verdict from those of the last 1.5 s.
  Meaning meaning(double t, const sim_world::TrafficLightSpec& plan) const;
  static const char* describe(Meaning meaning);

 private:
  std::deque<std::pair<double, sim_world::LightColour>> readings_;  // the last 10 in view
  sim_world::LightColour phase_ = sim_world::LightColour::kDark;    // last lit colour seen
  double phase_start_ = 0;
  bool flashing_seen_ = false;
  Meaning flashing_ = Meaning::kUnknown;
};

}  // namespace zeus::reference::process
