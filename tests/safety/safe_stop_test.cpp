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

// What the profile's encoder makes of an actuation (daemon/vehicle command_values), written
// out here independently of the core: propulsion max(accel, floor), friction brake
// max(brake, floor - accel, 0); the car decelerates by brake - propulsion.
struct Split {
  double propulsion;
  double brake;
  double decel() const { return brake - propulsion; }
};
Split split(const Limits& l, const Actuation& a) {
  const double floor = l.propulsion_min_mps2;
  return {std::max(a.accel_mps2, floor),
          std::max(a.brake_decel_mps2, std::max(0.0, floor - a.accel_mps2))};
}

// A point mass driven by what the frames command.
void drive_frames(Rig& rig) {
  if (!rig.out.actuation.enable) return;
  const double decel = split(rig.config.limits, rig.out.actuation).decel();
  rig.report.speed_mps = std::max(0.0, rig.report.speed_mps - decel * 0.01);
}

// Engaged at `speed` with the client's setpoints settled on (accel, brake); the speed is held
// there (a test-only treadmill) until the stop.
Rig settled(double speed, double accel, double brake) {
  Rig rig;
  rig.config.limits.propulsion_min_mps2 = -1.0;  // like both shipped profiles
  rig.encoder.propulsion_min_mps2 = -1.0;
  rig.report.speed_mps = speed;
  rig.hold_accel = accel;
  rig.to_engaged();
  for (int i = 0; i < 200; ++i) rig.tick(rig.command(0.0, accel, brake));
  EXPECT_NEAR(rig.out.actuation.accel_mps2, accel, 1e-9);
  EXPECT_NEAR(rig.out.actuation.brake_decel_mps2, brake, 1e-9);
  return rig;
}

// Braking at 4 m/s^2 at 12 m/s, then `estop`: a ramp that starts from zero brake releases the
// brake and stops in 29.9 m instead of 17.8 m.
TEST(SafeStop, AnEstopWhileBrakingHardNeverBrakesLess) {
  Rig rig = settled(12.0, 0.0, 4.0);
  const Limits& l = rig.config.limits;
  const double before = split(l, rig.out.actuation).decel();
  ASSERT_NEAR(before, 4.0, 1e-9);
  double brake = rig.out.actuation.brake_decel_mps2;
  double distance = 0.0;
  rig.tick(rig.command(0.0, 0.0, 4.0), {Request::kEstop});
  ASSERT_EQ(rig.mode(), Mode::kSafeStop);
  int steps = 0;
  while (rig.report.speed_mps > l.standstill_speed_mps && steps++ < 1000) {
    const Actuation& a = rig.out.actuation;
    EXPECT_GE(split(l, a).decel(), before - 1e-9) << "step " << steps;
    EXPECT_GE(a.brake_decel_mps2, brake - 1e-12) << "step " << steps;
    EXPECT_LE(split(l, a).propulsion, 0.0);
    brake = a.brake_decel_mps2;
    distance += rig.report.speed_mps * 0.01;
    drive_frames(rig);
    rig.tick();
  }
  EXPECT_LT(distance, 12.0 * 12.0 / (2 * 4.0) + 0.2);  // 18 m, not 30
  for (int i = 0; i < 50; ++i) rig.tick();
  EXPECT_GE(rig.out.actuation.brake_decel_mps2, l.brake_hold_decel_mps2);
  EXPECT_TRUE(rig.out.actuation.brake_hold);
}

// Brake 4 with accel +2, then the client dies: a ramp that releases the brake with propulsion
// still positive speeds the car up during the safe stop (8.44 -> 8.88 m/s).
TEST(SafeStop, ACommandTimeoutWithBrakeAndPropulsionNeverSpeedsUp) {
  Rig rig = settled(9.1, 2.0, 4.0);
  const Limits& l = rig.config.limits;
  rig.tick(std::nullopt, {}, 110 * kMillisecond);  // the commander died
  ASSERT_EQ(rig.mode(), Mode::kSafeStop);
  EXPECT_LE(split(l, rig.out.actuation).propulsion, 0.0);  // at once, not ramped
  EXPECT_GE(rig.out.actuation.brake_decel_mps2, 4.0);
  double speed = rig.report.speed_mps;
  int steps = 0;
  while (rig.report.speed_mps > l.standstill_speed_mps && steps++ < 1000) {
    EXPECT_LE(split(l, rig.out.actuation).propulsion, 0.0) << "step " << steps;
    drive_frames(rig);
    EXPECT_LE(rig.report.speed_mps, speed) << "step " << steps;
    speed = rig.report.speed_mps;
    rig.tick();
  }
  EXPECT_LT(steps, 1000);
}

// Decelerating harder than the stop's own target: the stop keeps it, it never eases off.
TEST(SafeStop, KeepsADecelerationAboveItsTarget) {
  Rig rig = settled(20.0, -3.5, 0.0);
  const Limits& l = rig.config.limits;
  ASSERT_NEAR(split(l, rig.out.actuation).decel(), 3.5, 1e-9);
  rig.tick(rig.command(0.0, -3.5), {Request::kDisengage});
  for (int i = 0; i < 100; ++i) {
    EXPECT_NEAR(split(l, rig.out.actuation).decel(), 3.5, 1e-9) << i;
    EXPECT_LE(rig.out.actuation.accel_mps2, 0.0);
    EXPECT_GE(rig.out.actuation.accel_mps2, l.propulsion_min_mps2);  // regen, the brake the rest
    rig.tick();
  }
}

// Regeneration first, then the friction brake, within the stop's jerk.
TEST(SafeStop, RampsThroughRegenerationThenTheBrake) {
  Rig rig = settled(20.0, 0.0, 0.0);
  const Limits& l = rig.config.limits;
  rig.tick(rig.command(0.0, 0.0), {Request::kDisengage});
  double previous = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Actuation& a = rig.out.actuation;
    const double decel = split(l, a).decel();
    EXPECT_LE(decel - previous, l.safe_stop_jerk_mps3 * 0.01 + 1e-12) << i;
    EXPECT_GE(decel, previous - 1e-12) << i;
    if (a.brake_decel_mps2 > 0.0) {
      EXPECT_DOUBLE_EQ(a.accel_mps2, l.propulsion_min_mps2) << i;
    }
    previous = decel;
    rig.tick();
  }
  EXPECT_NEAR(previous, -l.safe_stop_decel_mps2, 1e-9);
  EXPECT_NEAR(rig.out.actuation.brake_decel_mps2, -l.safe_stop_decel_mps2 + l.propulsion_min_mps2,
              1e-9);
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
  // Propulsion is removed at once (it does not ramp down from +1), then the ramp starts at 0.
  EXPECT_DOUBLE_EQ(rig.out.actuation.accel_mps2, -l.safe_stop_jerk_mps3 * 0.01);
  double previous = 0.0;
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
  // 0 -> -2.4 at 2.5 m/s^3 takes 0.96 s; from then on exactly the target.
  EXPECT_NEAR(previous, l.safe_stop_decel_mps2, 1e-12);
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
  rig.report.speed_mps = 0.0;  // stopped again (the plausible speed falls at its bound)
  for (int i = 0; i < 10 && !rig.state.standstill; ++i) rig.tick();
  ASSERT_TRUE(rig.state.standstill);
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
