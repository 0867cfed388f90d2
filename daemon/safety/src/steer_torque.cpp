// panda's GM torque limits (opendbc safety: steer_torque_cmd_checks with driver limiting),
// moved out of the profile's encoder so they sit behind the core's coverage gate.
#include "steer_torque.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "zeus/safety/limit_table.hpp"

namespace zeus::safety::detail {
namespace {

dbc::Error problem(const std::string& field, double value, const char* rule) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  return {field + ": " + std::string(buf, res.ptr) + " (" + rule + ")"};
}

}  // namespace

double limit_steer_torque(const SteerTorqueLimits& l, double target_rad,
                          const VehicleReport& measured, double last_torque) {
  double desired = l.kp_per_rad * (target_rad - measured.steer_angle_rad);
  double driver = measured.driver_torque_nm * l.driver_torque_per_nm;
  if (!std::isfinite(desired) || !std::isfinite(driver)) {
    desired = 0.0;  // an unusable measurement: let go, within the rate limit
    driver = 0.0;
  }
  // The harder the driver steers against us, the less we may apply (never past zero).
  const double hi = std::max(
      std::min(l.max_torque, l.max_torque + (l.driver_allowance + driver) * l.driver_factor), 0.0);
  const double lo = std::min(
      std::max(-l.max_torque, -l.max_torque + (-l.driver_allowance + driver) * l.driver_factor),
      0.0);
  desired = std::clamp(desired, lo, hi);
  const double up = last_torque + (last_torque >= 0.0 ? l.max_rate_up : l.max_rate_down);
  const double down = last_torque - (last_torque > 0.0 ? l.max_rate_down : l.max_rate_up);
  return std::round(std::clamp(desired, down, up));
}

dbc::Result<void> validate_frame_rules(const Config& config) {
  const Limits& l = config.limits;  // propulsion_min_mps2: validate()'s table
  if (config.encoder != nullptr && config.decoder == nullptr) {
    return dbc::Error{"decoder: missing (every frame the encoder emits is decoded and checked)"};
  }
  if (!l.steer_torque) return {};
  const SteerTorqueLimits& t = *l.steer_torque;
  for (const auto& field : kSteerTorqueFields) {
    const double value = t.*field.member;
    if (!std::isfinite(value) || value < 0.0 || (!field.zero_ok && value == 0.0)) {
      return problem(std::string("limits.steer_torque.") + field.key, value,
                     field.zero_ok ? "must be >= 0" : "must be > 0");
    }
  }
  if (t.frame_period_ns <= 0 || t.frame_period_ns % config.period_ns != 0) {
    return problem("limits.steer_torque.frame_period_ns", static_cast<double>(t.frame_period_ns),
                   "must be a whole multiple of period_ns");
  }
  return {};
}

}  // namespace zeus::safety::detail
