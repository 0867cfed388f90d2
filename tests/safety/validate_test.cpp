// Config validation names the field and the value.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string_view>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

TEST(Validate, DefaultsAreValid) {
  EXPECT_TRUE(validate(make_config(nullptr)).ok());
  EXPECT_TRUE(validate(Config{}).ok());
}

TEST(Validate, EachBrokenFieldIsNamed) {
  struct Case {
    const char* expect;  // substring of the message
    std::function<void(Config&)> breakit;
  };
  const std::vector<Case> cases = {
      // The scalar limits, named by their profile key (and member where it differs), with the
      // value and range in the profile's unit (kLimitTable).
      {"limits.wheelbase_m: 0 m is outside (0, 20] m", [](Config& c) { c.limits.wheelbase_m = 0; }},
      {"limits.steer_ratio: nan is outside (0, 100]",
       [](Config& c) { c.limits.steer_ratio = NAN; }},
      {"limits.steer_angle_max_rad: 30 rad is outside (0, 1.4 * steer_ratio] = (0, 21] rad",
       [](Config& c) { c.limits.steer_angle_max_rad = 30; }},
      {"limits.lat_accel_max_mps2: -1 m/s^2 is outside (0, 20] m/s^2",
       [](Config& c) { c.limits.lat_accel_max_mps2 = -1; }},
      {"limits.lat_jerk_max_mps3: inf m/s^3 is outside (0, 100] m/s^3",
       [](Config& c) { c.limits.lat_jerk_max_mps3 = INFINITY; }},
      {"limits.accel_max_mps2: 0 m/s^2 is outside (0, 20] m/s^2",
       [](Config& c) { c.limits.accel_max_mps2 = 0; }},
      {"limits.accel_min_mps2: 1 m/s^2 is outside [-20, 0) m/s^2",
       [](Config& c) { c.limits.accel_min_mps2 = 1; }},
      {"limits.jerk_up_max_mps3: 0 m/s^3 is outside (0, 100] m/s^3",
       [](Config& c) { c.limits.jerk_up_max_mps3 = 0; }},
      {"limits.jerk_down_max_mps3: 0 m/s^3 is outside (0, 100] m/s^3",
       [](Config& c) { c.limits.jerk_down_max_mps3 = 0; }},
      {"limits.speed_max_mps: 0 m/s is outside (0, 150] m/s",
       [](Config& c) { c.limits.speed_max_mps = 0; }},
      {"limits.overspeed_decel_mps2: 9 m/s^2 is outside [0, -accel_min_mps2] = [0, 3.5] m/s^2",
       [](Config& c) { c.limits.overspeed_decel_mps2 = 9; }},
      {"limits.brake_decel_max_mps2: 0 m/s^2 is outside (0, 20] m/s^2",
       [](Config& c) { c.limits.brake_decel_max_mps2 = 0; }},
      {"limits.brake_rate_max_mps3: 0 m/s^3 is outside (0, 1000] m/s^3",
       [](Config& c) { c.limits.brake_rate_max_mps3 = 0; }},
      {"limits.standstill_speed_mps: -1 m/s is outside [0, 1] m/s",
       [](Config& c) { c.limits.standstill_speed_mps = -1; }},
      {"limits.brake_hold_decel_mps2: 5 m/s^2 is outside (0, brake_decel_max_mps2] = (0, 4] m/s^2",
       [](Config& c) { c.limits.brake_hold_decel_mps2 = 5; }},
      {"limits.safe_stop_decel_mps2: 0.5 m/s^2 is outside [accel_min_mps2, 0) = [-3.5, 0) m/s^2",
       [](Config& c) { c.limits.safe_stop_decel_mps2 = 0.5; }},
      {"limits.safe_stop_decel_mps2: -4 m/s^2 is outside [accel_min_mps2, 0) = [-3.5, 0) m/s^2",
       [](Config& c) { c.limits.safe_stop_decel_mps2 = -4; }},
      {"limits.safe_stop_jerk_mps3: 0 m/s^3 is outside (0, 100] m/s^3",
       [](Config& c) { c.limits.safe_stop_jerk_mps3 = 0; }},
      {"limits.park_after_standstill_s (Limits::park_after_standstill_ns): -1e-09 s is outside "
       "[0, 3600] s",
       [](Config& c) { c.limits.park_after_standstill_ns = -1; }},
      {"limits.command_timeout_ms (Limits::command_timeout_ns): 0 ms is outside (0, 10000] ms",
       [](Config& c) { c.limits.command_timeout_ns = 0; }},
      {"limits.command_timeout_ms (Limits::command_timeout_ns): 20000 ms is outside (0, 10000] ms",
       [](Config& c) { c.limits.command_timeout_ns = 20 * kSecond; }},
      {"limits.feedback_lag_periods: 0 periods is outside [1, 1000] periods",
       [](Config& c) { c.limits.feedback_lag_periods = 0; }},
      {"limits.override_steer_torque_nm: 0 Nm is outside (0, 100] Nm",
       [](Config& c) { c.limits.override_steer_torque_nm = 0; }},
      {"limits.override_brake_pedal: 2 is outside (0, 1]",
       [](Config& c) { c.limits.override_brake_pedal = 2; }},
      {"limits.override_accel_pedal: 0 is outside (0, 1]",
       [](Config& c) { c.limits.override_accel_pedal = 0; }},
      {"limits.slow_speed_mps: 99 m/s is outside (0, speed_max_mps] = (0, 30] m/s",
       [](Config& c) { c.limits.slow_speed_mps = 99; }},
      {"limits.health_rules (count): 9",
       [](Config& c) {
         c.limits.health_rules.assign(9, {"x", HealthReaction::kWarn});
       }},
      {"limits.steer_rate_table (count): 0", [](Config& c) { c.limits.steer_rate_table.clear(); }},
      {"limits.steer_rate_table[1].speed_mps: 0",
       [](Config& c) {
         c.limits.steer_rate_table = {{0, 1}, {0, 1}};
       }},
      {"limits.steer_rate_table[0].speed_mps: -1",
       [](Config& c) {
         c.limits.steer_rate_table = {{-1, 1}};
       }},
      {"limits.steer_rate_table[0].speed_mps: nan",
       [](Config& c) {
         c.limits.steer_rate_table = {{NAN, 1}};
       }},
      {"limits.steer_rate_table[0].max_rate_radps: 0",
       [](Config& c) {
         c.limits.steer_rate_table = {{0, 0}};
       }},
      {"limits.steer_rate_table[0].max_rate_radps: nan",
       [](Config& c) {
         c.limits.steer_rate_table = {{0, NAN}};
       }},
      {"limits.health_rules[0].sensor: empty",
       [](Config& c) {
         c.limits.health_rules = {{"", HealthReaction::kWarn}};
       }},
      {"period_ns: 0", [](Config& c) { c.period_ns = 0; }},
      {"rx (count): 17",
       [](Config& c) {
         c.rx.assign(17, {"m", kPeriod, 0, false});
       }},
      {"rx[1] speed_report.period_ns: 0", [](Config& c) { c.rx[1].period_ns = 0; }},
      {"rx[0] steering_report.counter_modulo: 1", [](Config& c) { c.rx[0].counter_modulo = 1; }},
      {"tx_whitelist[0].id: 2048", [](Config& c) { c.tx_whitelist[0].id = 0x800; }},
      {"tx_whitelist[1].len: 9", [](Config& c) { c.tx_whitelist[1].len = 9; }},
      {"tx_whitelist[0].min_interval_ns: -1",
       [](Config& c) { c.tx_whitelist[0].min_interval_ns = -1; }},
      {"tx_whitelist[1].min_interval_ns: 1.1e+10",
       [](Config& c) { c.tx_whitelist[1].min_interval_ns = 11 * kSecond; }},
      {"tx_whitelist (count): 17",
       [](Config& c) {
         c.tx_whitelist.assign(17, {0x10, false, 8});
       }},
      {"longitudinal.propulsion_min_mps2: 0.5 m/s^2 is outside [-20, 0] m/s^2",
       [](Config& c) { c.limits.propulsion_min_mps2 = 0.5; }},
      {"longitudinal.propulsion_min_mps2: -21 m/s^2 is outside [-20, 0] m/s^2",
       [](Config& c) { c.limits.propulsion_min_mps2 = -21; }},
      {"limits.ecu_enable_grace_ms (Limits::ecu_enable_grace_ns): 0 ms is outside (0, 10000] ms",
       [](Config& c) { c.limits.ecu_enable_grace_ns = 0; }},
      {"limits.plausible_decel_mps2: 0 m/s^2 is outside (0, 100] m/s^2",
       [](Config& c) { c.limits.plausible_decel_mps2 = 0; }},
      {"limits.speed_mismatch_mps: nan m/s is outside (0, 50] m/s",
       [](Config& c) { c.limits.speed_mismatch_mps = NAN; }},
      {"limits.speed_mismatch_fraction: 2 is outside [0, 1]",
       [](Config& c) { c.limits.speed_mismatch_fraction = 2; }},
      {"limits.speed_mismatch_debounce_ms (Limits::speed_mismatch_debounce_ns): 0 ms is outside "
       "(0, 10000] ms",
       [](Config& c) { c.limits.speed_mismatch_debounce_ns = 0; }},
  };
  for (const Case& c : cases) {
    Config config = make_config(nullptr);
    c.breakit(config);
    const auto valid = validate(config);
    ASSERT_FALSE(valid.ok()) << c.expect;
    const std::string& problem = valid.error_message();
    EXPECT_NE(problem.find(c.expect), std::string::npos) << problem;
    if (std::string_view(c.expect).find(" is outside ") != std::string_view::npos) {
      EXPECT_EQ(problem, c.expect);  // a table limit: the whole message
    }
  }
  Config with_rules = make_config(nullptr);
  with_rules.limits.health_rules = {{"gnss", HealthReaction::kSlow}};
  EXPECT_TRUE(validate(with_rules).ok());
  Config edges = make_config(nullptr);
  edges.limits.propulsion_min_mps2 = 0.0;  // a car whose powertrain does not brake
  edges.limits.speed_mismatch_fraction = 0.0;
  edges.tx_whitelist[0].min_interval_ns = 10 * kSecond;
  EXPECT_TRUE(validate(edges).ok());
  Config extended = make_config(nullptr);
  extended.tx_whitelist[0] = {0x1FFFFFFF, true, 64};
  EXPECT_TRUE(validate(extended).ok());
}

}  // namespace
}  // namespace zeus::safety::test
