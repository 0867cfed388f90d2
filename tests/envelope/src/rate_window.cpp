#include "rate_window.hpp"

#include <algorithm>
#include <cmath>

namespace zeus::envelope::detail {
namespace {

// rate × duration where an unlimited rate allows anything (inf × 0 would be NaN).
double allowance(double rate, double seconds) {
  return std::isinf(rate) ? kUnlimited : rate * seconds;
}

struct Allowed {
  double by_time = 0.0;
  double by_steps = 0.0;
  double fastest = 0.0;

  void add(double rate, double dt_s, double cap_s) {
    by_time += allowance(rate, dt_s);
    by_steps += allowance(rate, cap_s);
    fastest = std::max(fastest, rate);
  }
  double bound(double slack_s, double tolerance) const {
    return std::min(by_time + allowance(fastest, slack_s), by_steps) + tolerance;
  }
};

}  // namespace

std::optional<RateExcess> RateWindow::push(std::int64_t stamp_ns, double value,
                                           const Interval& interval, double tolerance, bool check) {
  std::optional<RateExcess> worst;
  double worst_excess = 0.0;
  if (check && !points_.empty()) {
    const double slack_s = static_cast<double>(slack_ns_) * 1e-9;
    Allowed up, down;
    std::int64_t later_ns = stamp_ns;
    Interval between = interval;
    for (auto it = points_.rbegin(); it != points_.rend(); ++it) {
      const double dt_s =
          static_cast<double>(std::max<std::int64_t>(0, later_ns - it->stamp_ns)) * 1e-9;
      up.add(between.up_rate, dt_s, between.step_cap_s);
      down.add(between.down_rate, dt_s, between.step_cap_s);
      const double change = value - it->value;
      const double bound =
          change >= 0.0 ? up.bound(slack_s, tolerance) : down.bound(slack_s, tolerance);
      if (std::isfinite(bound) && std::fabs(change) > bound + 1e-12) {
        const double excess = std::fabs(change) - bound;
        if (!worst || excess > worst_excess) {
          worst_excess = excess;
          worst = RateExcess{change, bound, static_cast<double>(stamp_ns - it->stamp_ns) * 1e-9};
        }
      }
      later_ns = it->stamp_ns;
      between = it->interval;
    }
  }
  // After a violation the run starts again from this point: one bad frame is reported once
  // (and the way back from it once), not by every later frame within the window.
  if (worst) points_.clear();
  points_.push_back({stamp_ns, value, interval});
  while (!points_.empty() && stamp_ns - points_.front().stamp_ns > window_ns_) points_.pop_front();
  return worst;
}

}  // namespace zeus::envelope::detail
