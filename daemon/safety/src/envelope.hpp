// The envelope: each setpoint clamped first to its static/speed-dependent bounds, then to
// what is reachable from the last sent value within the rate limits. When the two disagree
// (the bound moved faster than the rate allows, e.g. speed rose), the rate wins and the value
// moves toward the bound at the full rate: a step in the setpoint is never emitted.
#pragma once

#include "zeus/safety/core.hpp"

namespace zeus::safety::detail {

// Records every clamp into the outputs (or nowhere, for the core's own safe-stop targets).
class ClampLog {
 public:
  ClampLog(Outputs* outputs, Counters* counters) : outputs_(outputs), counters_(counters) {}
  static ClampLog silent() { return {nullptr, nullptr}; }

  // value clamped to [lo, hi]; a clamp is logged under `below` / `above`.
  double clamp(double value, double lo, double hi, Bound below, Bound above);
  void record(Bound bound, double requested, double applied);

 private:
  Outputs* outputs_;
  Counters* counters_;
};

// |steer| bound at this speed: the angle limit, tightened by the lateral-acceleration limit.
double steer_envelope_rad(const Limits& limits, double speed_mps);

double limit_steer(const Limits& limits, double target_rad, double last_rad, double speed_mps,
                   double dt_s, ClampLog& log);

struct AccelBounds {
  double speed_cap_mps;  // Limits::speed_max_mps, or lower while a `slow` reaction is active
  double jerk_up_mps3;
  double jerk_down_mps3;
};
double limit_accel(const Limits& limits, const AccelBounds& bounds, double target_mps2,
                   double last_mps2, double speed_mps, double dt_s, ClampLog& log);

double limit_brake(const Limits& limits, double target_mps2, double last_mps2, double dt_s,
                   ClampLog& log);

// A gear change passes only at standstill with the brake held; otherwise the gear stays.
Gear limit_gear(const Limits& limits, Gear requested, Gear current, bool standstill,
                double brake_decel_mps2, ClampLog& log);

}  // namespace zeus::safety::detail
