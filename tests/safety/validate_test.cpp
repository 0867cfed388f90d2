// Config validation names the field and the value.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

TEST(Validate, DefaultsAreValid) {
  EXPECT_EQ(validate(make_config(nullptr)), std::nullopt);
  EXPECT_EQ(validate(Config{}), std::nullopt);
}

TEST(Validate, EachBrokenFieldIsNamed) {
  struct Case {
    const char* expect;  // substring of the message
    std::function<void(Config&)> breakit;
  };
  const std::vector<Case> cases = {
      {"limits.wheelbase_m: 0", [](Config& c) { c.limits.wheelbase_m = 0; }},
      {"limits.steer_ratio: nan", [](Config& c) { c.limits.steer_ratio = NAN; }},
      {"limits.steer_angle_max_rad: 30", [](Config& c) { c.limits.steer_angle_max_rad = 30; }},
      {"limits.lat_accel_max_mps2", [](Config& c) { c.limits.lat_accel_max_mps2 = -1; }},
      {"limits.lat_jerk_max_mps3", [](Config& c) { c.limits.lat_jerk_max_mps3 = INFINITY; }},
      {"limits.accel_max_mps2", [](Config& c) { c.limits.accel_max_mps2 = 0; }},
      {"limits.accel_min_mps2", [](Config& c) { c.limits.accel_min_mps2 = 1; }},
      {"limits.jerk_up_max_mps3", [](Config& c) { c.limits.jerk_up_max_mps3 = 0; }},
      {"limits.jerk_down_max_mps3", [](Config& c) { c.limits.jerk_down_max_mps3 = 0; }},
      {"limits.speed_max_mps", [](Config& c) { c.limits.speed_max_mps = 0; }},
      {"limits.overspeed_decel_mps2", [](Config& c) { c.limits.overspeed_decel_mps2 = 9; }},
      {"limits.brake_decel_max_mps2", [](Config& c) { c.limits.brake_decel_max_mps2 = 0; }},
      {"limits.brake_rate_max_mps3", [](Config& c) { c.limits.brake_rate_max_mps3 = 0; }},
      {"limits.standstill_speed_mps", [](Config& c) { c.limits.standstill_speed_mps = -1; }},
      {"limits.brake_hold_decel_mps2", [](Config& c) { c.limits.brake_hold_decel_mps2 = 5; }},
      {"limits.safe_stop_decel_mps2", [](Config& c) { c.limits.safe_stop_decel_mps2 = 0.5; }},
      {"limits.safe_stop_decel_mps2", [](Config& c) { c.limits.safe_stop_decel_mps2 = -4; }},
      {"limits.safe_stop_jerk_mps3", [](Config& c) { c.limits.safe_stop_jerk_mps3 = 0; }},
      {"limits.park_after_standstill_ns",
       [](Config& c) { c.limits.park_after_standstill_ns = -1; }},
      {"limits.command_timeout_ns", [](Config& c) { c.limits.command_timeout_ns = 0; }},
      {"limits.feedback_lag_periods", [](Config& c) { c.limits.feedback_lag_periods = 0; }},
      {"limits.override_steer_torque_nm", [](Config& c) { c.limits.override_steer_torque_nm = 0; }},
      {"limits.override_brake_pedal", [](Config& c) { c.limits.override_brake_pedal = 2; }},
      {"limits.override_accel_pedal", [](Config& c) { c.limits.override_accel_pedal = 0; }},
      {"limits.slow_speed_mps", [](Config& c) { c.limits.slow_speed_mps = 99; }},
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
      {"limits.propulsion_min_mps2: 0.5", [](Config& c) { c.limits.propulsion_min_mps2 = 0.5; }},
      {"limits.propulsion_min_mps2: -21", [](Config& c) { c.limits.propulsion_min_mps2 = -21; }},
      {"limits.ecu_enable_grace_ns: 0", [](Config& c) { c.limits.ecu_enable_grace_ns = 0; }},
      {"limits.plausible_decel_mps2: 0", [](Config& c) { c.limits.plausible_decel_mps2 = 0; }},
      {"limits.speed_mismatch_mps: nan", [](Config& c) { c.limits.speed_mismatch_mps = NAN; }},
      {"limits.speed_mismatch_fraction: 2",
       [](Config& c) { c.limits.speed_mismatch_fraction = 2; }},
      {"limits.speed_mismatch_debounce_ns: 0",
       [](Config& c) { c.limits.speed_mismatch_debounce_ns = 0; }},
  };
  for (const Case& c : cases) {
    Config config = make_config(nullptr);
    c.breakit(config);
    const auto problem = validate(config);
    ASSERT_TRUE(problem.has_value()) << c.expect;
    EXPECT_NE(problem->find(c.expect), std::string::npos) << *problem;
  }
  Config with_rules = make_config(nullptr);
  with_rules.limits.health_rules = {{"gnss", HealthReaction::kSlow}};
  EXPECT_EQ(validate(with_rules), std::nullopt);
  Config edges = make_config(nullptr);
  edges.limits.propulsion_min_mps2 = 0.0;  // a car whose powertrain does not brake
  edges.limits.speed_mismatch_fraction = 0.0;
  edges.tx_whitelist[0].min_interval_ns = 10 * kSecond;
  EXPECT_EQ(validate(edges), std::nullopt);
  Config extended = make_config(nullptr);
  extended.tx_whitelist[0] = {0x1FFFFFFF, true, 64};
  EXPECT_EQ(validate(extended), std::nullopt);
}

}  // namespace
}  // namespace zeus::safety::test
