#include "rate_window.hpp"

#include <algorithm>
#include <cmath>

namespace zeus::envelope::detail {

std::optional<RateExcess> RateWindow::push(std::int64_t stamp_ns, double value, double up_rate,
                                           double down_rate, double tolerance, bool check) {
  std::optional<RateExcess> worst;
  double worst_excess = 0.0;
  if (check && !points_.empty()) {
    const double jitter_s = static_cast<double>(jitter_ns_) * 1e-9;
    double allowed_up = 0.0, allowed_down = 0.0, fastest_up = 0.0, fastest_down = 0.0;
    std::int64_t later_ns = stamp_ns;
    double interval_up = up_rate, interval_down = down_rate;
    for (auto it = points_.rbegin(); it != points_.rend(); ++it) {
      const double dt_s =
          static_cast<double>(std::max<std::int64_t>(0, later_ns - it->stamp_ns)) * 1e-9;
      // inf * 0 would be NaN: an unlimited interval allows anything across it.
      allowed_up += std::isinf(interval_up) ? kUnlimited : interval_up * dt_s;
      allowed_down += std::isinf(interval_down) ? kUnlimited : interval_down * dt_s;
      fastest_up = std::max(fastest_up, interval_up);
      fastest_down = std::max(fastest_down, interval_down);
      const double change = value - it->value;
      const double bound = change >= 0.0 ? allowed_up + fastest_up * jitter_s + tolerance
                                         : allowed_down + fastest_down * jitter_s + tolerance;
      if (std::isfinite(bound) && std::fabs(change) > bound + 1e-12) {
        const double excess = std::fabs(change) - bound;
        if (!worst || excess > worst_excess) {
          worst_excess = excess;
          worst = RateExcess{change, bound, static_cast<double>(stamp_ns - it->stamp_ns) * 1e-9};
        }
      }
      later_ns = it->stamp_ns;
      interval_up = it->up_rate;
      interval_down = it->down_rate;
    }
  }
  // After a violation the run starts again from this point: one bad frame is reported once
  // (and the way back from it once), not by every later frame within the window.
  if (worst) points_.clear();
  points_.push_back({stamp_ns, value, up_rate, down_rate});
  while (!points_.empty() && stamp_ns - points_.front().stamp_ns > window_ns_) points_.pop_front();
  return worst;
}

}  // namespace zeus::envelope::detail
