// The gear rule for every frame as sent: gear frames repeat the request until the car reports
// the new gear, so while a shift is pending (request != reported gear) every step's actuation
// must stand still with the brake held and no propulsion, not only the step that changed it.
#include <gtest/gtest.h>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

// Engaged at standstill in Park with the brake at the hold value.
Rig parked_with_brake_held() {
  Rig rig;
  rig.report.gear = Gear::kPark;
  rig.to_engaged();
  const double hold = rig.config.limits.brake_hold_decel_mps2;
  for (int i = 0; i < 30; ++i) rig.tick(rig.command(0.0, 0.0, hold));
  EXPECT_DOUBLE_EQ(rig.out.actuation.brake_decel_mps2, hold);
  return rig;
}

// Issue #11: P -> D with the brake at 1.5, then the client releases the brake: the ECU saw
// the gear request with the brake at 1.24-1.39 m/s^2.
TEST(Gear, APendingShiftKeepsTheBrakeHeldInEveryFrame) {
  Rig rig = parked_with_brake_held();
  const double hold = rig.config.limits.brake_hold_decel_mps2;
  rig.tick(rig.command(0.0, 0.0, hold, Gear::kDrive));
  ASSERT_EQ(rig.out.actuation.gear, Gear::kDrive);
  for (int i = 1; i <= 20; ++i) {
    const double release = std::max(0.0, hold - 0.1 * i);
    rig.tick(rig.command(0.0, 0.5, release));  // brake off, a little throttle
    const auto frames = decode(rig.out);
    ASSERT_TRUE(frames.has_value());
    ASSERT_EQ(frames->gear, Gear::kDrive) << i;  // still requested: the car reports Park
    EXPECT_GE(rig.out.actuation.brake_decel_mps2, hold) << i;
    EXPECT_GE(frames->brake_decel_mps2, hold - 0.02) << i;  // the frame's 1/50 resolution
    EXPECT_LE(rig.out.actuation.accel_mps2, 0.0) << i;
    EXPECT_TRUE(rig.out.actuation.brake_hold) << i;
  }
  // The car reports Drive: nothing pending, the client's brake release goes through.
  rig.report.gear = Gear::kDrive;
  for (int i = 0; i < 30; ++i) rig.tick(rig.command(0.0, 0.0, 0.0));
  EXPECT_EQ(rig.out.actuation.gear, Gear::kDrive);
  EXPECT_DOUBLE_EQ(rig.out.actuation.brake_decel_mps2, 0.0);
}

TEST(Gear, APendingShiftFallsBackToTheReportedGearWhenTheCarMoves) {
  Rig rig = parked_with_brake_held();
  const double hold = rig.config.limits.brake_hold_decel_mps2;
  rig.tick(rig.command(0.0, 0.0, hold, Gear::kDrive));
  ASSERT_EQ(rig.out.actuation.gear, Gear::kDrive);
  rig.report.speed_mps = 1.0;  // rolling before the shift is done
  rig.tick(rig.command(0.0, 0.0, hold));
  EXPECT_EQ(rig.out.actuation.gear, Gear::kPark);
  ASSERT_FALSE(rig.out.clamps.empty());
  EXPECT_EQ(rig.out.clamps.begin()->bound, Bound::kGearNotAllowed);
  EXPECT_DOUBLE_EQ(rig.out.clamps.begin()->requested, static_cast<double>(Gear::kDrive));
  EXPECT_DOUBLE_EQ(rig.out.clamps.begin()->applied, static_cast<double>(Gear::kPark));
}

TEST(Gear, AShiftNeedsNoPropulsion) {
  Rig rig = parked_with_brake_held();
  const double hold = rig.config.limits.brake_hold_decel_mps2;
  for (int i = 0; i < 10; ++i) rig.tick(rig.command(0.0, 0.2, hold));
  ASSERT_GT(rig.out.actuation.accel_mps2, 0.0);
  rig.tick(rig.command(0.0, 0.2, hold, Gear::kDrive));
  EXPECT_EQ(rig.out.actuation.gear, Gear::kPark);
  rig.tick(rig.command(0.0, -0.5, hold, Gear::kDrive));  // accel back to <= 0 within its jerk
  for (int i = 0; i < 10 && rig.out.actuation.gear != Gear::kDrive; ++i) {
    rig.tick(rig.command(0.0, -0.5, hold, Gear::kDrive));
  }
  EXPECT_EQ(rig.out.actuation.gear, Gear::kDrive);
}

TEST(Gear, RequestingTheGearTheCarIsInIsNoShift) {
  Rig rig;
  rig.report.speed_mps = 10.0;
  rig.to_engaged();
  rig.tick(rig.command(0.0, 0.0, 0.0, Gear::kDrive));  // moving, brake off: no change anyway
  EXPECT_EQ(rig.out.actuation.gear, Gear::kDrive);
  EXPECT_TRUE(rig.out.clamps.empty());
}

}  // namespace
}  // namespace zeus::safety::test
