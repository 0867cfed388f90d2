// The one table of the scalar safety limits: the key a profile writes, the Limits member it
// sets, the unit it is written in (and the factor to the member's unit), and the range the core
// accepts. Pure data, walked by validate(), by the profile loader (daemon/vehicle) and by the
// test that holds docs/vehicle.md's and docs/safety.md's limits tables to it, so a limit is
// defined once. The lists in Limits (steer_rate_table, health_rules) and the steering-torque
// hook are checked by validate() itself.
#pragma once

#include <array>
#include <cstddef>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "zeus/dbc/result.hpp"
#include "zeus/safety/limits.hpp"
#include "zeus/safety/types.hpp"

namespace zeus::safety {

// One end of a limit's range, in the unit the profile writes: `value`, or `value` times another
// limit of the same section (`times`, its key) where the end depends on it.
struct LimitBound {
  double value = 0.0;
  std::string_view times{};  // empty: a constant end
  bool open = false;         // the end itself lies outside the range
};

struct LimitSpec {
  std::string_view section;  // the profile's section: "limits" or "longitudinal"
  std::string_view key;      // as the profile writes it, e.g. "command_timeout_ms"
  std::string_view member;   // the Limits member it sets, e.g. "command_timeout_ns"
  std::variant<double Limits::*, TimeNs Limits::*, int Limits::*> field;
  std::string_view unit;  // the profile's unit; empty for a ratio or a fraction
  double to_member;       // member value = profile value * to_member (ms -> ns: 1e6)
  bool whole;             // the profile writes a whole number
  LimitBound lo;
  LimitBound hi;
};

inline constexpr double kMsToNs = 1e6;
inline constexpr double kSToNs = 1e9;

// The table's rows, written with builders so each row says only what is particular to it.
namespace limit_rows {

constexpr LimitBound above(double value, std::string_view times = {}) {
  return {value, times, true};
}
constexpr LimitBound at_least(double value, std::string_view times = {}) {
  return {value, times, false};
}
constexpr LimitBound below(double value, std::string_view times = {}) {
  return {value, times, true};
}
constexpr LimitBound at_most(double value, std::string_view times = {}) {
  return {value, times, false};
}

// A real-valued limit in `limits:` written in its member's unit, its key the member's name.
constexpr LimitSpec real(std::string_view key, double Limits::*field, std::string_view unit,
                         LimitBound lo, LimitBound hi) {
  return {"limits", key, key, field, unit, 1.0, false, lo, hi};
}
// A time the profile writes in whole milliseconds (member in ns).
constexpr LimitSpec millis(std::string_view key, std::string_view member, TimeNs Limits::*field,
                           LimitBound lo, LimitBound hi) {
  return {"limits", key, member, field, "ms", kMsToNs, true, lo, hi};
}
// A time the profile writes in seconds (member in ns).
constexpr LimitSpec seconds(std::string_view key, std::string_view member, TimeNs Limits::*field,
                            LimitBound lo, LimitBound hi) {
  return {"limits", key, member, field, "s", kSToNs, false, lo, hi};
}
// A whole number of something.
constexpr LimitSpec count(std::string_view key, int Limits::*field, std::string_view unit,
                          LimitBound lo, LimitBound hi) {
  return {"limits", key, key, field, unit, 1.0, true, lo, hi};
}
constexpr LimitSpec in_section(std::string_view section, LimitSpec spec) {
  spec.section = section;
  return spec;
}

// Ranges: the envelope's geometry and rates stay physical; a road-wheel angle below ~80 deg
// keeps tan() monotonic over the envelope; a safe stop decelerates, within the longitudinal
// envelope; the powertrain cannot brake harder than the car does in a safe stop's split.
// Units: "" for a ratio or a fraction (pedal positions 0..1).
inline constexpr LimitSpec kRows[] = {
    real("wheelbase_m", &Limits::wheelbase_m, "m", above(0), at_most(20)),
    real("steer_ratio", &Limits::steer_ratio, "", above(0), at_most(100)),
    real("steer_angle_max_rad", &Limits::steer_angle_max_rad, "rad", above(0),
         at_most(1.4, "steer_ratio")),
    real("lat_accel_max_mps2", &Limits::lat_accel_max_mps2, "m/s^2", above(0), at_most(20)),
    real("lat_jerk_max_mps3", &Limits::lat_jerk_max_mps3, "m/s^3", above(0), at_most(100)),
    real("accel_max_mps2", &Limits::accel_max_mps2, "m/s^2", above(0), at_most(20)),
    real("accel_min_mps2", &Limits::accel_min_mps2, "m/s^2", at_least(-20), below(0)),
    real("jerk_up_max_mps3", &Limits::jerk_up_max_mps3, "m/s^3", above(0), at_most(100)),
    real("jerk_down_max_mps3", &Limits::jerk_down_max_mps3, "m/s^3", above(0), at_most(100)),
    real("speed_max_mps", &Limits::speed_max_mps, "m/s", above(0), at_most(150)),
    real("overspeed_decel_mps2", &Limits::overspeed_decel_mps2, "m/s^2", at_least(0),
         at_most(-1, "accel_min_mps2")),
    real("brake_decel_max_mps2", &Limits::brake_decel_max_mps2, "m/s^2", above(0), at_most(20)),
    real("brake_rate_max_mps3", &Limits::brake_rate_max_mps3, "m/s^3", above(0), at_most(1000)),
    real("standstill_speed_mps", &Limits::standstill_speed_mps, "m/s", at_least(0), at_most(1)),
    real("brake_hold_decel_mps2", &Limits::brake_hold_decel_mps2, "m/s^2", above(0),
         at_most(1, "brake_decel_max_mps2")),
    real("safe_stop_decel_mps2", &Limits::safe_stop_decel_mps2, "m/s^2",
         at_least(1, "accel_min_mps2"), below(0)),
    real("safe_stop_jerk_mps3", &Limits::safe_stop_jerk_mps3, "m/s^3", above(0), at_most(100)),
    seconds("park_after_standstill_s", "park_after_standstill_ns",
            &Limits::park_after_standstill_ns, at_least(0), at_most(3600)),
    millis("command_timeout_ms", "command_timeout_ns", &Limits::command_timeout_ns, above(0),
           at_most(10000)),
    count("feedback_lag_periods", &Limits::feedback_lag_periods, "periods", at_least(1),
          at_most(1000)),
    real("override_steer_torque_nm", &Limits::override_steer_torque_nm, "Nm", above(0),
         at_most(100)),
    real("override_brake_pedal", &Limits::override_brake_pedal, "", above(0), at_most(1)),
    real("override_accel_pedal", &Limits::override_accel_pedal, "", above(0), at_most(1)),
    real("slow_speed_mps", &Limits::slow_speed_mps, "m/s", above(0), at_most(1, "speed_max_mps")),
    in_section("longitudinal", real("propulsion_min_mps2", &Limits::propulsion_min_mps2, "m/s^2",
                                    at_least(-20), at_most(0))),
    millis("ecu_enable_grace_ms", "ecu_enable_grace_ns", &Limits::ecu_enable_grace_ns, above(0),
           at_most(10000)),
    real("plausible_decel_mps2", &Limits::plausible_decel_mps2, "m/s^2", above(0), at_most(100)),
    real("speed_mismatch_mps", &Limits::speed_mismatch_mps, "m/s", above(0), at_most(50)),
    real("speed_mismatch_fraction", &Limits::speed_mismatch_fraction, "", at_least(0), at_most(1)),
    millis("speed_mismatch_debounce_ms", "speed_mismatch_debounce_ns",
           &Limits::speed_mismatch_debounce_ns, above(0), at_most(10000)),
};

}  // namespace limit_rows

inline constexpr const auto& kLimitTable = limit_rows::kRows;
inline constexpr std::size_t kLimitCount = std::size(kLimitTable);

// Every table limit's value in its member's unit, indexed like kLimitTable.
using LimitValues = std::array<double, kLimitCount>;
LimitValues limit_values(const Limits& limits);
// Sets every table member from `values` (whole-number members rounded). Only for values that
// pass check_limit(): an integer member cannot hold what is out of range.
void set_limits(const LimitValues& values, Limits& limits);

// The index of the limit `key` in `section`; nullopt when the table has none.
std::optional<std::size_t> find_limit(std::string_view section, std::string_view key);

// Whether limit `index` of `values` is finite and in its range (ends that depend on another
// limit read it from `values`); if not, the error says what is wrong in the profile's terms, e.g.
// "20000 ms is outside (0, 10000] ms" or "30 rad is outside (0, 1.4 * steer_ratio] = (0, 1.4] rad".
dbc::Result<void> check_limit(std::size_t index, const LimitValues& values);

// A limit's range as the docs write it: "(0, 10000]", "[0, -accel_min_mps2]".
std::string range_text(const LimitSpec& spec);

// How validate() names a limit of a Limits built in code: its profile key, and the member
// where that differs ("limits.command_timeout_ms (Limits::command_timeout_ns)").
std::string limit_name(const LimitSpec& spec);

// The fields of the `steer_torque_from_angle` hook (Limits::steer_torque), in one place for the
// profile loader (which key, required or not, at the key's line) and validate(): each must be
// finite and > 0, or >= 0 where zero_ok.
struct SteerTorqueField {
  const char* key;
  double SteerTorqueLimits::*member;
  bool required;
  bool zero_ok;
};
inline constexpr SteerTorqueField kSteerTorqueFields[] = {
    {"kp_per_rad", &SteerTorqueLimits::kp_per_rad, true, false},
    {"max_torque", &SteerTorqueLimits::max_torque, true, false},
    {"max_rate_up", &SteerTorqueLimits::max_rate_up, true, false},
    {"max_rate_down", &SteerTorqueLimits::max_rate_down, true, false},
    {"driver_allowance", &SteerTorqueLimits::driver_allowance, false, true},
    {"driver_factor", &SteerTorqueLimits::driver_factor, false, false},
    {"driver_torque_per_nm", &SteerTorqueLimits::driver_torque_per_nm, false, false},
};

}  // namespace zeus::safety
