// Config validation: every field with a rule, reported as "field: value (rule)".
#include <charconv>
#include <cmath>

#include "steer_torque.hpp"
#include "zeus/safety/core.hpp"

namespace zeus::safety {
namespace {

std::string number(double value) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, res.ptr);
}

std::string problem(const std::string& field, double value, const char* rule) {
  return field + ": " + number(value) + " (" + rule + ")";
}

// lo <= value <= hi, with either end made strict where zero would be meaningless.
struct Rule {
  const char* field;
  double value;
  double lo;
  double hi;
  bool lo_strict = true;
  bool hi_strict = false;
};

std::optional<std::string> check(const Rule& r) {
  const bool lo_ok = r.lo_strict ? r.value > r.lo : r.value >= r.lo;
  const bool hi_ok = r.hi_strict ? r.value < r.hi : r.value <= r.hi;
  if (std::isfinite(r.value) && lo_ok && hi_ok) return std::nullopt;
  return problem(std::string("limits.") + r.field, r.value, "out of range or not finite");
}

}  // namespace

std::optional<std::string> validate(const Config& config) {
  const Limits& l = config.limits;
  const Rule rules[] = {
      {"wheelbase_m", l.wheelbase_m, 0.0, 20.0},
      {"steer_ratio", l.steer_ratio, 0.0, 100.0},
      // Road-wheel angle stays below ~80 deg so tan() is monotonic over the envelope.
      {"steer_angle_max_rad", l.steer_angle_max_rad, 0.0, 1.4 * l.steer_ratio},
      {"lat_accel_max_mps2", l.lat_accel_max_mps2, 0.0, 20.0},
      {"lat_jerk_max_mps3", l.lat_jerk_max_mps3, 0.0, 100.0},
      {"accel_max_mps2", l.accel_max_mps2, 0.0, 20.0},
      {"accel_min_mps2", l.accel_min_mps2, -20.0, 0.0, false, true},
      {"jerk_up_max_mps3", l.jerk_up_max_mps3, 0.0, 100.0},
      {"jerk_down_max_mps3", l.jerk_down_max_mps3, 0.0, 100.0},
      {"speed_max_mps", l.speed_max_mps, 0.0, 150.0},
      {"overspeed_decel_mps2", l.overspeed_decel_mps2, 0.0, -l.accel_min_mps2, false},
      {"brake_decel_max_mps2", l.brake_decel_max_mps2, 0.0, 20.0},
      {"brake_rate_max_mps3", l.brake_rate_max_mps3, 0.0, 1000.0},
      {"standstill_speed_mps", l.standstill_speed_mps, 0.0, 1.0, false},
      {"brake_hold_decel_mps2", l.brake_hold_decel_mps2, 0.0, l.brake_decel_max_mps2},
      // A safe stop must decelerate, and within the longitudinal envelope.
      {"safe_stop_decel_mps2", l.safe_stop_decel_mps2, l.accel_min_mps2, 0.0, false, true},
      {"safe_stop_jerk_mps3", l.safe_stop_jerk_mps3, 0.0, 100.0},
      {"park_after_standstill_ns", static_cast<double>(l.park_after_standstill_ns), 0.0,
       3600.0 * static_cast<double>(kSecond), false},
      {"command_timeout_ns", static_cast<double>(l.command_timeout_ns), 0.0,
       10.0 * static_cast<double>(kSecond)},
      {"feedback_lag_periods", static_cast<double>(l.feedback_lag_periods), 1.0, 1000.0, false},
      {"override_steer_torque_nm", l.override_steer_torque_nm, 0.0, 100.0},
      {"override_brake_pedal", l.override_brake_pedal, 0.0, 1.0},
      {"override_accel_pedal", l.override_accel_pedal, 0.0, 1.0},
      {"slow_speed_mps", l.slow_speed_mps, 0.0, l.speed_max_mps},
      {"health_rules (count)", static_cast<double>(l.health_rules.size()), 0.0,
       static_cast<double>(kMaxHealthRules), false},
      {"steer_rate_table (count)", static_cast<double>(l.steer_rate_table.size()), 1.0, 64.0,
       false},
      // <= 0: the powertrain cannot brake harder than the car does in a safe stop's split.
      {"propulsion_min_mps2", l.propulsion_min_mps2, -20.0, 0.0, false},
      {"ecu_enable_grace_ns", static_cast<double>(l.ecu_enable_grace_ns), 0.0,
       10.0 * static_cast<double>(kSecond)},
      {"plausible_decel_mps2", l.plausible_decel_mps2, 0.0, 100.0},
      {"speed_mismatch_mps", l.speed_mismatch_mps, 0.0, 50.0},
      {"speed_mismatch_fraction", l.speed_mismatch_fraction, 0.0, 1.0, false},
      {"speed_mismatch_debounce_ns", static_cast<double>(l.speed_mismatch_debounce_ns), 0.0,
       10.0 * static_cast<double>(kSecond)},
  };
  for (const Rule& r : rules) {
    if (auto err = check(r)) return err;
  }
  for (std::size_t i = 0; i < l.steer_rate_table.size(); ++i) {
    const RateBreakpoint& p = l.steer_rate_table[i];
    const std::string at = "limits.steer_rate_table[" + std::to_string(i) + "]";
    const bool increasing = i == 0 || p.speed_mps > l.steer_rate_table[i - 1].speed_mps;
    if (!std::isfinite(p.speed_mps) || p.speed_mps < 0.0 || !increasing) {
      return problem(at + ".speed_mps", p.speed_mps, "must be >= 0 and strictly increasing");
    }
    if (!std::isfinite(p.max_rate_radps) || p.max_rate_radps <= 0.0) {
      return problem(at + ".max_rate_radps", p.max_rate_radps, "must be > 0");
    }
  }
  for (std::size_t i = 0; i < l.health_rules.size(); ++i) {
    if (l.health_rules[i].sensor.empty()) {
      return "limits.health_rules[" + std::to_string(i) + "].sensor: empty name";
    }
  }
  if (config.period_ns <= 0) {
    return problem("period_ns", static_cast<double>(config.period_ns), "must be > 0");
  }
  if (config.rx.size() > kMaxRxMessages) {
    return problem("rx (count)", static_cast<double>(config.rx.size()), "at most 16 messages");
  }
  for (std::size_t i = 0; i < config.rx.size(); ++i) {
    const RxMessage& m = config.rx[i];
    const std::string at = "rx[" + std::to_string(i) + "] " + m.name;
    if (m.period_ns <= 0) {
      return problem(at + ".period_ns", static_cast<double>(m.period_ns), "must be > 0");
    }
    if (m.counter_modulo == 1) {
      return problem(at + ".counter_modulo", 1.0, "0 (no counter) or >= 2");
    }
  }
  if (config.tx_whitelist.size() > kMaxTxMessages) {
    return problem("tx_whitelist (count)", static_cast<double>(config.tx_whitelist.size()),
                   "at most 16 messages");
  }
  for (std::size_t i = 0; i < config.tx_whitelist.size(); ++i) {
    const TxMessage& m = config.tx_whitelist[i];
    const std::string at = "tx_whitelist[" + std::to_string(i) + "]";
    const auto max_id = m.extended ? dbc::CanFrame::kMaxExtendedId : dbc::CanFrame::kMaxStandardId;
    if (m.id > max_id) return problem(at + ".id", static_cast<double>(m.id), "beyond the id range");
    if (!dbc::is_valid_fd_len(m.len)) {
      return problem(at + ".len", static_cast<double>(m.len), "not a CAN (FD) length");
    }
    if (m.min_interval_ns < 0 || m.min_interval_ns > 10 * kSecond) {
      return problem(at + ".min_interval_ns", static_cast<double>(m.min_interval_ns),
                     "0 (unchecked) .. 10 s");
    }
  }
  return detail::validate_frame_rules(config);
}

}  // namespace zeus::safety
