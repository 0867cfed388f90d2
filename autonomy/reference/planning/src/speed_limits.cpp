#include "zeus/reference/planning/speed_limits.hpp"

#include <algorithm>
#include <cmath>

namespace zeus::reference {

std::vector<SpeedLimitZone> path_speed_limits(
    const Path& path, double s_from, double s_to, const SpeedLimitConfig& config,
    const std::function<double(const Eigen::Vector2d&)>& posted) {
  std::vector<SpeedLimitZone> zones;
  s_from = std::max(0.0, s_from);
  s_to = std::min(path.length(), s_to);
  for (double s = s_from; s < s_to; s += config.sample_m) {
    const PathPoint p = path.at(s);
    double limit = 1e9;
    const double kappa = std::abs(p.curvature);
    if (kappa > 1e-4) limit = std::sqrt(config.lateral_accel_mps2 / kappa);
    if (posted) {
      const double v = posted({p.x, p.y});
      if (v > 0) limit = std::min(limit, std::max(0.5, v - config.posted_margin_mps));
    }
    if (limit >= 1e8) continue;
    limit = std::floor(limit / config.quantum_mps) * config.quantum_mps;
    const double end = std::min(s_to, s + config.sample_m);
    if (!zones.empty() && zones.back().limit == limit && std::abs(zones.back().s_end - s) < 1e-9)
      zones.back().s_end = end;
    else
      zones.push_back({s, end, limit});
  }
  return zones;
}

}  // namespace zeus::reference
