#include "envelope.hpp"

#include <algorithm>
#include <cmath>

namespace zeus::safety::detail {

void ClampLog::record(Bound bound, double requested, double applied) {
  if (outputs_ == nullptr) return;
  outputs_->clamps.push_back({bound, requested, applied});
  ++counters_->clamps;
}

double ClampLog::clamp(double value, double lo, double hi, Bound below, Bound above) {
  if (value < lo) {
    record(below, value, lo);
    return lo;
  }
  if (value > hi) {
    record(above, value, hi);
    return hi;
  }
  return value;
}

double steer_envelope_rad(const Limits& limits, double speed_mps) {
  const double v2 = speed_mps * speed_mps;
  if (v2 <= 0.0) return limits.steer_angle_max_rad;
  const double lat_rad = steer_from_curvature(limits, limits.lat_accel_max_mps2 / v2);
  return std::min(limits.steer_angle_max_rad, lat_rad);
}

double limit_steer(const Limits& limits, double target_rad, double last_rad, double speed_mps,
                   double dt_s, ClampLog& log) {
  const double max = limits.steer_angle_max_rad;
  double v = log.clamp(target_rad, -max, max, Bound::kSteerAngle, Bound::kSteerAngle);
  const double lat = steer_envelope_rad(limits, speed_mps);
  v = log.clamp(v, -lat, lat, Bound::kLatAccel, Bound::kLatAccel);

  const double step = max_steer_rate_radps(limits, speed_mps) * dt_s;
  v = log.clamp(v, last_rad - step, last_rad + step, Bound::kSteerRate, Bound::kSteerRate);

  // Lateral jerk ~ v^2 * d(curvature)/dt, so curvature may move by jerk * dt / v^2 per step.
  const double v2 = speed_mps * speed_mps;
  if (v2 > 0.0) {
    const double dk = limits.lat_jerk_max_mps3 * dt_s / v2;
    const double k_last = curvature_from_steer(limits, last_rad);
    const double lo = steer_from_curvature(limits, k_last - dk);
    const double hi = steer_from_curvature(limits, k_last + dk);
    v = log.clamp(v, lo, hi, Bound::kLatJerk, Bound::kLatJerk);
  }
  return v;
}

double limit_accel(const Limits& limits, const AccelBounds& bounds, double target_mps2,
                   double last_mps2, double speed_mps, double dt_s, ClampLog& log) {
  const double speed = std::fabs(speed_mps);
  double upper = limits.accel_max_mps2;
  Bound upper_bound = Bound::kAccelMax;
  if (speed > bounds.speed_cap_mps) {
    upper = -limits.overspeed_decel_mps2;
    upper_bound = Bound::kSpeedCap;
  } else if (speed >= bounds.speed_cap_mps) {
    upper = 0.0;
    upper_bound = Bound::kSpeedCap;
  }
  double v = log.clamp(target_mps2, limits.accel_min_mps2, upper, Bound::kAccelMin, upper_bound);
  v = log.clamp(v, last_mps2 - bounds.jerk_down_mps3 * dt_s, last_mps2 + bounds.jerk_up_mps3 * dt_s,
                Bound::kJerkDown, Bound::kJerkUp);
  return v;
}

double limit_brake(const Limits& limits, double target_mps2, double last_mps2, double dt_s,
                   ClampLog& log) {
  double v =
      log.clamp(target_mps2, 0.0, limits.brake_decel_max_mps2, Bound::kBrakeMin, Bound::kBrakeMax);
  const double step = limits.brake_rate_max_mps3 * dt_s;
  return log.clamp(v, last_mps2 - step, last_mps2 + step, Bound::kBrakeRate, Bound::kBrakeRate);
}

Gear limit_gear(const Limits& limits, Gear target, const Actuation& last, const ShiftContext& car,
                Actuation& actuation, ClampLog& log) {
  if (target == Gear::kNone || target == car.reported) return target;
  const double hold = limits.brake_hold_decel_mps2;
  if (target == last.gear && last.brake_decel_mps2 >= hold) {
    actuation.brake_decel_mps2 = std::max(actuation.brake_decel_mps2, hold);
    actuation.accel_mps2 = std::min(actuation.accel_mps2, 0.0);
  }
  // This step's brake frame may not be due: the ECU then acts on the newest one already sent,
  // so that one must hold the car too.
  if (car.standstill && actuation.brake_decel_mps2 >= hold && actuation.accel_mps2 <= 0.0 &&
      car.brake_on_bus_mps2 >= hold) {
    return target;
  }
  log.record(Bound::kGearNotAllowed, static_cast<double>(target),
             static_cast<double>(car.reported));
  return car.reported;
}

Longitudinal safe_stop_longitudinal(const Limits& limits, const Actuation& last, bool standstill,
                                    double dt_s) {
  // What reached the car, without propulsion: the same friction brake, no positive accel. Its
  // deceleration is at least the one commanded before (removing propulsion only adds).
  const double accel_now = std::max(std::min(last.accel_mps2, 0.0), limits.propulsion_min_mps2);
  const double brake_now = friction_brake_mps2(limits, last);
  const double now = brake_now - accel_now;
  const double stop = -limits.safe_stop_decel_mps2;
  const double target = now < stop ? std::min(stop, now + limits.safe_stop_jerk_mps3 * dt_s) : now;
  const double missing = target - now;
  const double lowest = std::max(limits.propulsion_min_mps2, limits.accel_min_mps2);
  const double regen = std::min(missing, std::max(0.0, accel_now - lowest));
  Longitudinal out{accel_now - regen, brake_now + missing - regen};
  if (standstill) {
    const double ramp = brake_now + limits.brake_rate_max_mps3 * dt_s;
    out.brake_decel_mps2 =
        std::max(out.brake_decel_mps2, std::min(limits.brake_hold_decel_mps2, ramp));
  }
  return out;
}

}  // namespace zeus::safety::detail
