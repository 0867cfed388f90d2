// Geometry helpers, the rate-table interpolation and the longitudinal split.
#include "zeus/safety/limits.hpp"

#include <algorithm>
#include <cmath>

namespace zeus::safety {

double curvature_from_steer(const Limits& limits, double steer_angle_rad) {
  return std::tan(steer_angle_rad / limits.steer_ratio) / limits.wheelbase_m;
}

double steer_from_curvature(const Limits& limits, double curvature_1pm) {
  return limits.steer_ratio * std::atan(curvature_1pm * limits.wheelbase_m);
}

double max_steer_rate_radps(const Limits& limits, double speed_mps) {
  const auto& table = limits.steer_rate_table;  // validated: non-empty, speeds increasing
  const double v = std::fabs(speed_mps);
  if (v <= table.front().speed_mps) return table.front().max_rate_radps;
  for (std::size_t i = 1; i < table.size(); ++i) {
    if (v <= table[i].speed_mps) {
      const RateBreakpoint& a = table[i - 1];
      const RateBreakpoint& b = table[i];
      const double t = (v - a.speed_mps) / (b.speed_mps - a.speed_mps);
      return a.max_rate_radps + t * (b.max_rate_radps - a.max_rate_radps);
    }
  }
  return table.back().max_rate_radps;
}

double propulsion_mps2(const Limits& limits, const Actuation& actuation) {
  return std::max(actuation.accel_mps2, limits.propulsion_min_mps2);
}

double friction_brake_mps2(const Limits& limits, const Actuation& actuation) {
  return std::max(actuation.brake_decel_mps2,
                  std::max(0.0, limits.propulsion_min_mps2 - actuation.accel_mps2));
}

double total_decel_mps2(const Limits& limits, const Actuation& actuation) {
  return friction_brake_mps2(limits, actuation) - propulsion_mps2(limits, actuation);
}

}  // namespace zeus::safety
