// The speed limits along the local path that the velocity planner takes as zones: the posted
// limit where the path runs (a function of the map position: the map's maxspeed tags and the
// scenario's zones) less a margin, and the curvature's, v <= sqrt(a_lat / |kappa|), so the car
// slows before a bend instead of the controller's lateral-acceleration constraint cutting in.
#pragma once

#include <functional>
#include <vector>

#include "zeus/reference/common/path.hpp"
#include "zeus/reference/planning/velocity_planner.hpp"

namespace zeus::reference {

struct SpeedLimitConfig {
  double lateral_accel_mps2 = 1.5;  // bends taken at most this hard
  double posted_margin_mps = 0.3;   // below the posted limit
  double sample_m = 1.0;            // along the path
  double quantum_mps = 0.25;        // limits rounded down to this, so zones stay few
};

// 0 from `posted` means "not posted" (no zone).
std::vector<SpeedLimitZone> path_speed_limits(
    const Path& path, double s_from, double s_to, const SpeedLimitConfig& config,
    const std::function<double(const Eigen::Vector2d&)>& posted);

}  // namespace zeus::reference
