// How far a value may move between two frames of a run. The safety core limits each step's
// change to rate × dt with dt = min(time since the previous step, one control period), so
// between frames i and j the change is at most the smaller of
//   * by time:  Σ rate × (stamp difference) + the fastest rate × the stamp slack (a frame is
//               stamped after the step that computed it, so stamps can be closer than steps);
//   * by steps: Σ rate × (steps in the interval) × the control period (a late step never
//               allows a bigger jump);
// plus a tolerance (one LSB). Checking every pair within the window, not only neighbours,
// catches a sustained excess that the per-interval slack would hide.
#pragma once

#include <cstdint>
#include <deque>
#include <limits>
#include <optional>

namespace zeus::envelope::detail {

inline constexpr double kUnlimited = std::numeric_limits<double>::infinity();

struct RateExcess {
  double change = 0.0;  // signed: positive rose, negative fell
  double bound = 0.0;   // the most it could have moved that way
  double span_s = 0.0;  // between the two points
};

struct Interval {
  double up_rate = kUnlimited;  // per second, over the interval ending at the new point
  double down_rate = kUnlimited;
  double step_cap_s = kUnlimited;  // the most core time (steps × period) the interval holds
};

class RateWindow {
 public:
  RateWindow(std::int64_t window_ns, std::int64_t slack_ns)
      : window_ns_(window_ns), slack_ns_(slack_ns) {}

  void reset() { points_.clear(); }

  // Adds a point at the end of `interval`. With `check`, returns the worst earlier point it
  // moved further from than allowed (and the window then restarts at this point).
  std::optional<RateExcess> push(std::int64_t stamp_ns, double value, const Interval& interval,
                                 double tolerance, bool check);

 private:
  struct Point {
    std::int64_t stamp_ns;
    double value;
    Interval interval;  // the interval ending at this point
  };
  std::deque<Point> points_;
  std::int64_t window_ns_;
  std::int64_t slack_ns_;
};

}  // namespace zeus::envelope::detail
