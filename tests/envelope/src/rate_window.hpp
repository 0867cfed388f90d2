// How far a value may move between any two points of a run: the sum over the intervals in
// between of rate × duration, plus the stamp jitter at the fastest rate seen and a tolerance.
// Checking every pair within the window (not only neighbours) catches a sustained excess that
// the per-interval jitter slack would hide.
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

class RateWindow {
 public:
  RateWindow(std::int64_t window_ns, std::int64_t jitter_ns)
      : window_ns_(window_ns), jitter_ns_(jitter_ns) {}

  void reset() { points_.clear(); }
  bool empty() const { return points_.empty(); }

  // Adds a point; up/down_rate are the limits (per second) over the interval since the previous
  // point. With `check`, returns the worst pair that moved further than allowed (and the
  // window then restarts at this point).
  std::optional<RateExcess> push(std::int64_t stamp_ns, double value, double up_rate,
                                 double down_rate, double tolerance, bool check);

 private:
  struct Point {
    std::int64_t stamp_ns;
    double value;
    double up_rate;  // over the interval ending at this point
    double down_rate;
  };
  std::deque<Point> points_;
  std::int64_t window_ns_;
  std::int64_t jitter_ns_;
};

}  // namespace zeus::envelope::detail
