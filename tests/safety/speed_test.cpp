// The speed the envelope uses: the highest plausible one over every source (vehicle speed,
// wheel speeds, an independent reference), never falling faster than a car can brake; and the
// vehicle speed cross-checked against the wheel speeds.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

// The zeus_dbw profile's steering envelope (road-wheel angle).
void zeus_dbw_steering(Limits& l) {
  l.wheelbase_m = 2.7;
  l.steer_ratio = 1.0;
  l.steer_angle_max_rad = 0.55;
  l.steer_rate_table = {{0.0, 0.6}, {5.0, 0.4}, {15.0, 0.15}, {30.0, 0.06}};
  l.lat_accel_max_mps2 = 3.0;
  l.lat_jerk_max_mps3 = 5.0;
}

double lateral_accel(const Limits& l, double speed, double steer) {
  return speed * speed * std::fabs(curvature_from_steer(l, steer));
}

// One forged SpeedReport (speed 0 at 7.4 m/s, valid counter) taken at its word lets one steering
// frame out of the envelope: 0.6 rad/s vs 0.34 allowed, lateral 3.13 m/s^2, ~12 m/s^3 lateral jerk.
TEST(Speed, OneForgedLowSpeedDoesNotOpenTheSteeringEnvelope) {
  Rig rig;
  zeus_dbw_steering(rig.config.limits);
  const Limits& l = rig.config.limits;
  const double v = 7.4;
  rig.report.speed_mps = v;
  rig.wheel_speeds_follow = true;
  rig.hold_steer = 0.5;  // beyond the lateral bound at 7.4 m/s: sits on it
  rig.to_engaged();
  for (int i = 0; i < 100; ++i) rig.tick(rig.current());
  const double before = rig.out.actuation.steer_angle_rad;
  ASSERT_NEAR(lateral_accel(l, v, before), l.lat_accel_max_mps2, 1e-9);
  ASSERT_NEAR(max_steer_rate_radps(l, v), 0.34, 1e-12);
  rig.wheel_speeds_follow = false;  // the wheels keep saying 7.4
  rig.report.speed_mps = 0.0;       // forged
  rig.tick(rig.current());
  const double after = rig.out.actuation.steer_angle_rad;
  EXPECT_LE(std::fabs(after - before), 0.34 * 0.01 + 1e-12);
  EXPECT_LE(lateral_accel(l, v, after), l.lat_accel_max_mps2 + 1e-9);
  const double dk = std::fabs(curvature_from_steer(l, after) - curvature_from_steer(l, before));
  EXPECT_LE(v * v * dk, l.lat_jerk_max_mps3 * 0.01 + 1e-9);
  EXPECT_DOUBLE_EQ(rig.out.plausible_speed_mps, v);
  EXPECT_FALSE(rig.state.standstill);
  EXPECT_EQ(rig.mode(), Mode::kEngaged);  // one step of disagreement is within the debounce
}

TEST(Speed, WithoutAnotherSourceASpeedFallsNoFasterThanACarBrakes) {
  Rig rig;
  rig.report.speed_mps = 7.4;
  rig.tick();
  rig.report.speed_mps = 0.0;
  rig.tick();
  const double fall = rig.config.limits.plausible_decel_mps2 * 0.01;
  EXPECT_DOUBLE_EQ(rig.out.plausible_speed_mps, 7.4 - fall);
  EXPECT_FALSE(rig.state.standstill);
  for (int i = 0; i < 100; ++i) rig.tick();
  EXPECT_DOUBLE_EQ(rig.out.plausible_speed_mps, 0.0);
  EXPECT_TRUE(rig.state.standstill);
}

TEST(Speed, TheReferenceSpeedCountsWhenFinite) {
  Rig rig;
  rig.inputs.reference_speed_mps = -6.0;  // reversing: |speed|
  rig.tick();
  EXPECT_DOUBLE_EQ(rig.out.plausible_speed_mps, 6.0);
  Rig garbage;
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    garbage.inputs.reference_speed_mps = bad;
    garbage.tick();
    EXPECT_DOUBLE_EQ(garbage.out.plausible_speed_mps, 0.0) << bad;
  }
}

TEST(Speed, TheEngageGuardUsesTheHighestSpeed) {
  Rig rig;
  rig.report.speed_mps = 29.0;  // below the 30 m/s cap
  rig.report.has_wheel_speeds = true;
  rig.report.wheel_speed_mps = {31.0, 31.0, 31.0, 31.0};  // within the mismatch tolerance
  rig.to_armed();
  rig.tick(rig.current(), {Request::kEngage});
  EXPECT_EQ(rig.reply().reason, Refusal::kOverspeed);
}

TEST(Speed, VehicleAndWheelSpeedsDisagreeingFaultsAfterTheDebounce) {
  Rig rig;
  const Limits& l = rig.config.limits;
  rig.report.has_wheel_speeds = true;
  rig.report.speed_mps = 20.0;
  rig.report.wheel_speed_mps = {18.1, 18.1, 18.1, 18.1};  // 1.9 < 10 % of 20
  for (int i = 0; i < 30; ++i) rig.tick();
  EXPECT_FALSE(rig.state.latched.any());
  rig.report.speed_mps = 3.0;
  rig.report.wheel_speed_mps = {1.5, 1.5, 1.5, 1.5};  // 1.5 apart: at the 1.5 m/s floor
  for (int i = 0; i < 30; ++i) rig.tick();
  EXPECT_FALSE(rig.state.latched.any());
  rig.report.speed_mps = 0.0;  // a stuck (or forged) vehicle speed
  rig.report.wheel_speed_mps = {7.4, 7.4, 7.4, 7.4};
  rig.tick();
  const TimeNs since = rig.now_ns;
  while (rig.now_ns + kPeriod - since <= l.speed_mismatch_debounce_ns) {
    rig.tick();
    ASSERT_FALSE(rig.out.faults.has(Fault::kSpeedMismatch));
  }
  rig.tick();
  EXPECT_TRUE(rig.out.faults.has(Fault::kSpeedMismatch));
  EXPECT_EQ(rig.mode(), Mode::kFault);
  // A NaN wheel speed disagrees with everything.
  Rig nan;
  nan.report.has_wheel_speeds = true;
  nan.report.wheel_speed_mps[2] = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 12; ++i) nan.tick();
  EXPECT_TRUE(nan.state.latched.has(Fault::kSpeedMismatch));
}

TEST(Speed, WithoutWheelSpeedsThereIsNothingToCompare) {
  Rig rig;
  rig.report.speed_mps = 10.0;
  rig.report.wheel_speed_mps = {0.0, 0.0, 0.0, 0.0};  // not mapped by the profile
  for (int i = 0; i < 30; ++i) rig.tick();
  EXPECT_FALSE(rig.state.latched.any());
}

}  // namespace
}  // namespace zeus::safety::test
