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

// The gear rule, for every frame as sent (gear frames repeat the request until the car has
// shifted): while the requested gear differs from the reported one (a shift is pending) the
// car stands still with the brake demand >= brake_hold_decel_mps2 and no propulsion
// (accel <= 0). A pending shift that held in the last step is held: its brake floor stays at
// brake_hold and its accel at <= 0 (never a step: they were there already). One that does not
// hold falls back to the reported gear (logged as kGearNotAllowed).
struct ShiftContext {
  Gear reported = Gear::kNone;  // the car's gear (kNone: unknown)
  bool standstill = false;
  double brake_on_bus_mps2 = 0.0;  // State::brake_on_bus_mps2 (frames of earlier steps)
};
Gear limit_gear(const Limits& limits, Gear target, const Actuation& last, const ShiftContext& car,
                Actuation& actuation, ClampLog& log);

// The safe stop's longitudinal setpoints, from the last sent ones: it never brakes less.
//  - Propulsion is removed at once (jerk limits bound propulsion increases, not its removal),
//    and the friction brake the encoder applied moves into the explicit demand, which then
//    never decreases; so accel stays in [propulsion_min, 0].
//  - The total deceleration (total_decel_mps2; removing propulsion only raised it) then ramps
//    at safe_stop_jerk_mps3 toward |safe_stop_decel_mps2| where it is below, and is never
//    lowered: regeneration first (down to propulsion_min and accel_min), the friction brake
//    the rest. So it is at least max(the one commanded before the stop, |safe_stop_decel|)
//    once the ramp is done, and never below the one before.
//  - At standstill the brake demand also rises to brake_hold_decel_mps2 at brake_rate_max.
struct Longitudinal {
  double accel_mps2 = 0.0;
  double brake_decel_mps2 = 0.0;
};
Longitudinal safe_stop_longitudinal(const Limits& limits, const Actuation& last, bool standstill,
                                    double dt_s);

}  // namespace zeus::safety::detail
