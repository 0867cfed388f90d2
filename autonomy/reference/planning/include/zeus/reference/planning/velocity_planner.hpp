// Velocity planning along the local path: control points (the start, speed-limit changes, the
// nearest stop) joined by constant-acceleration pieces. Everything is measured in the path's
// arc length. In v^2 over s every constraint is a line (limits flat, comfortable acceleration
// rising at 2 a_acc, comfortable braking towards a point falling at 2 a_dec), so the plan is
// their lower envelope and each piece of it has a constant acceleration.
//
// Stops: a stop line and the path's end always; a red light while red (unless it can no longer
// be stopped for at max_decel); a stop sign until the car has stood at it for the wait; a
// pedestrian in the path (a pseudo-obstacle `clearance` before it) while moving, or standing
// for less than the timeout after the car stopped for it (or for anything else within the wait
// zone before it). The planner keeps that memory; time
// is an input.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "zeus/reference/common/speed_profile.hpp"

namespace zeus::reference {

struct VelocityPlannerConfig {
  double max_speed = 10;        // m/s, where no limit is posted
  double comfort_accel = 1.0;   // m/s^2
  double comfort_decel = 1.5;   // m/s^2, positive
  double max_decel = 3.5;       // m/s^2: hardest planned braking (a stop beyond it is missed)
  double comfort_jerk = 2.0;    // m/s^3: the controller's limit; plans end their braking gently
  double stop_offset = 0.15;    // m before a line the car aims to stop (inside 0..0.30 m)
  double stop_sign_wait = 3.0;  // s standing at a stop sign
  double pedestrian_clearance = 4.0;  // m between the stop point and a pedestrian
  double pedestrian_timeout = 5.0;    // s standing for a pedestrian who does not move
  double pedestrian_wait_zone = 6.0;  // m: the car standing this near before one waits for it
  double standstill_speed = 0.1;      // m/s: below this the car stands
  double at_stop_distance = 1.0;      // m: standing this close to a stop point is at it
};

struct SpeedLimitZone {
  double s_begin = 0, s_end = 0;
  double limit = 0;  // m/s
};

enum class StopKind : std::uint8_t { kStopLine, kStopSign, kRedLight, kPedestrian, kPathEnd };
const char* to_string(StopKind kind);

struct StopPoint {
  std::int64_t id = 0;  // stable per line / sign / light / track, for the planner's memory
  StopKind kind = StopKind::kStopLine;
  double s = 0;  // the line (for a pedestrian: where the pedestrian is)
};

struct PedestrianInPath {
  std::int64_t track_id = 0;
  double s = 0;
  bool moving = false;
};

struct VelocityPlanInput {
  double now = 0;  // s
  double s = 0;    // the car's arc length
  double speed = 0;
  double path_length = 0;
  std::vector<SpeedLimitZone> limits;
  std::vector<StopPoint> stops;  // stop lines, stop signs, red lights
  std::vector<PedestrianInPath> pedestrians;
};

struct VelocityPlan {
  SpeedProfile profile;            // starts at the car's s and speed
  std::optional<StopPoint> stop;   // the stop the plan ends at (kPathEnd included)
  double stop_target_s = 0;        // where the car should come to rest
  std::vector<StopPoint> skipped;  // red lights too close to stop for
};

class VelocityPlanner {
 public:
  explicit VelocityPlanner(VelocityPlannerConfig config) : config_(config) {}
  VelocityPlan plan(const VelocityPlanInput& input);
  const VelocityPlannerConfig& config() const { return config_; }

 private:
  bool standing_at(const VelocityPlanInput& in, double target) const;

  VelocityPlannerConfig config_;
  std::map<std::int64_t, double> stop_sign_arrival_;  // id -> time the car first stood at it
  std::map<std::int64_t, bool> stop_sign_done_;
  std::map<std::int64_t, double> pedestrian_wait_;  // track -> time the car stood for it
  std::map<std::int64_t, bool> pedestrian_passed_;  // released after the timeout
};

// The profile from (s0, v0) to rest at `stop_s` (none: to `end_s` at the limit) under the
// limits, as constant-acceleration pieces. The pure core of the planner.
SpeedProfile plan_speed(const VelocityPlannerConfig& config, double s0, double v0, double end_s,
                        bool stop_at_end, const std::vector<SpeedLimitZone>& limits);

}  // namespace zeus::reference
