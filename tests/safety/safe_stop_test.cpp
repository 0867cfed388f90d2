// The safe-stop profile: decel target and jerk, steering held, brake hold, Park timing.
#include <gtest/gtest.h>

#include <cmath>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

// A car that follows the accel setpoint exactly (speed integrates it, never below zero).
void drive(Rig& rig) {
  const double a = rig.out.actuation.enable ? rig.out.actuation.accel_mps2 : 0.0;
  rig.report.speed_mps = std::max(0.0, rig.report.speed_mps + a * 0.01);
}

TEST(SafeStop, RampsToTheDecelWithinItsJerkAndStops) {
  Rig rig;
  rig.report.speed_mps = 15.0;
  rig.hold_accel = 1.0;
  rig.to_engaged();
  for (int i = 0; i < 100; ++i) rig.tick(rig.current());  // accel ramps to +1
  ASSERT_NEAR(rig.out.actuation.accel_mps2, 1.0, 1e-9);
  const double steer = rig.out.actuation.steer_angle_rad;
  rig.tick(std::nullopt, {}, 110 * kMillisecond);  // commander died
  ASSERT_EQ(rig.mode(), Mode::kSafeStop);
  const Limits& l = rig.config.limits;
  double previous = 1.0;
  int steps = 0;
  while (rig.report.speed_mps > l.standstill_speed_mps && steps++ < 2000) {
    const double a = rig.out.actuation.accel_mps2;
    EXPECT_LE(std::fabs(a - previous), l.safe_stop_jerk_mps3 * 0.01 + 1e-12);
    EXPECT_GE(a, l.safe_stop_decel_mps2 - 1e-12);
    EXPECT_DOUBLE_EQ(rig.out.actuation.steer_angle_rad, steer);  // steering held
    EXPECT_DOUBLE_EQ(rig.out.actuation.brake_decel_mps2, 0.0);   // decel through accel
    EXPECT_TRUE(rig.out.actuation.enable);
    EXPECT_TRUE(rig.out.clamps.empty());  // the core's own targets are not clamps
    previous = a;
    drive(rig);
    rig.tick();
  }
  EXPECT_LT(steps, 2000);
  // 1.0 -> -2.4 at 2.5 m/s^3 takes 1.36 s; from then on exactly the target.
  EXPECT_DOUBLE_EQ(previous, l.safe_stop_decel_mps2);
  EXPECT_EQ(rig.state.counters.safe_stops, 1u);
}

TEST(SafeStop, HoldsTheBrakeAtStandstillThenRequestsParkOnTime) {
  Rig rig;
  rig.to_safe_stop();  // already at standstill
  const Limits& l = rig.config.limits;
  const TimeNs since = rig.state.standstill_since_ns;
  // Brake ramps to the hold value within its rate.
  double previous = rig.out.actuation.brake_decel_mps2;
  while (rig.now_ns - since + kPeriod < l.park_after_standstill_ns) {
    rig.tick();
    const double b = rig.out.actuation.brake_decel_mps2;
    EXPECT_LE(b - previous, l.brake_rate_max_mps3 * 0.01 + 1e-12);
    EXPECT_LE(b, l.brake_hold_decel_mps2 + 1e-12);
    EXPECT_EQ(rig.out.actuation.gear, Gear::kNone) << rig.out.standstill_ns;
    previous = b;
  }
  EXPECT_DOUBLE_EQ(previous, l.brake_hold_decel_mps2);
  EXPECT_TRUE(rig.out.actuation.brake_hold);
  EXPECT_EQ(rig.out.standstill_ns, l.park_after_standstill_ns - kPeriod);
  rig.tick();  // exactly park_after_standstill_ns at standstill
  EXPECT_EQ(rig.out.standstill_ns, l.park_after_standstill_ns);
  EXPECT_EQ(rig.out.actuation.gear, Gear::kPark);
  // Until the car reports Park, keep holding.
  for (int i = 0; i < 10; ++i) rig.tick();
  EXPECT_EQ(rig.mode(), Mode::kSafeStop);
  EXPECT_TRUE(rig.out.actuation.brake_hold);
  rig.report.gear = Gear::kPark;
  rig.tick();
  EXPECT_EQ(rig.mode(), Mode::kStandby);
  EXPECT_FALSE(rig.out.actuation.enable);
}

TEST(SafeStop, RollingAgainRestartsTheParkTimer) {
  Rig rig;
  rig.to_safe_stop();
  for (int i = 0; i < 100; ++i) rig.tick();
  rig.report.speed_mps = 0.5;  // pushed, rolling
  rig.tick();
  EXPECT_EQ(rig.out.standstill_ns, 0);
  rig.report.speed_mps = 0.0;
  rig.tick();
  const TimeNs restart = rig.now_ns;
  EXPECT_EQ(rig.state.standstill_since_ns, restart);
  for (int i = 0; i < 150; ++i) rig.tick();
  EXPECT_EQ(rig.out.actuation.gear, Gear::kNone);  // only 1.5 s since it stopped again
}

TEST(SafeStop, SteeringIsPulledIntoALateralBoundThatShrinks) {
  Rig rig;
  rig.report.speed_mps = 5.0;
  rig.hold_steer = 1.0;
  rig.to_engaged();
  for (int i = 0; i < 50; ++i) rig.tick(rig.current());
  ASSERT_NEAR(rig.out.actuation.steer_angle_rad, 1.0, 1e-9);
  rig.tick(rig.current(), {Request::kDisengage});
  rig.report.speed_mps = 20.0;  // (a test-only jump) the held angle is now beyond the bound
  const double before = rig.out.actuation.steer_angle_rad;
  rig.tick();
  EXPECT_LT(rig.out.actuation.steer_angle_rad, before);
}

TEST(SafeStop, EstopWhileEngagedStops) {
  Rig rig;
  rig.to_engaged();
  rig.tick(rig.current(), {Request::kEstop});
  EXPECT_EQ(rig.mode(), Mode::kSafeStop);
  EXPECT_FALSE(rig.state.latched.any());
  rig.tick(rig.current(), {Request::kEstop});
  EXPECT_TRUE(rig.reply().accepted);
  EXPECT_EQ(rig.mode(), Mode::kSafeStop);
}

}  // namespace
}  // namespace zeus::safety::test
