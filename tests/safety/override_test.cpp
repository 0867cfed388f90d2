// Driver override: each threshold at, below and above; STANDBY in the same step; re-engaging
// needs an explicit arm.
#include <gtest/gtest.h>

#include <functional>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

struct OverrideCase {
  const char* name;
  std::function<void(VehicleReport&, double)> set;  // sets the input to `value`
  double threshold;
};

std::vector<OverrideCase> cases(const Limits& l) {
  return {
      {"steer torque +", [](VehicleReport& r, double v) { r.driver_torque_nm = v; },
       l.override_steer_torque_nm},
      {"steer torque -", [](VehicleReport& r, double v) { r.driver_torque_nm = -v; },
       l.override_steer_torque_nm},
      {"brake pedal", [](VehicleReport& r, double v) { r.brake_pedal = v; },
       l.override_brake_pedal},
      {"accel pedal", [](VehicleReport& r, double v) { r.accel_pedal = v; },
       l.override_accel_pedal},
  };
}

TEST(Override, ThresholdsAtBelowAbove) {
  const Limits limits;
  for (const OverrideCase& c : cases(limits)) {
    for (double factor : {0.99, 1.0, 1.01}) {
      SCOPED_TRACE(std::string(c.name) + " x" + std::to_string(factor));
      Rig rig;
      rig.to_engaged();
      c.set(rig.report, c.threshold * factor);
      rig.tick(rig.current());
      const bool over = factor > 1.0;
      EXPECT_EQ(rig.out.override_active, over);
      EXPECT_EQ(rig.mode(), over ? Mode::kStandby : Mode::kEngaged);
      EXPECT_EQ(rig.out.actuation.enable, !over);  // actuation stops in the same step
      EXPECT_EQ(rig.state.counters.overrides, over ? 1u : 0u);
    }
  }
}

TEST(Override, EcuFlagsCountAsOverride) {
  for (int flag = 0; flag < 3; ++flag) {
    Rig rig;
    rig.to_engaged();
    rig.report.override_steer = flag == 0;
    rig.report.override_accel = flag == 1;
    rig.report.override_brake = flag == 2;
    rig.tick(rig.current());
    EXPECT_EQ(rig.mode(), Mode::kStandby) << flag;
    EXPECT_EQ(rig.out.transition->event, Event::kOverride);
  }
}

TEST(Override, FromSafeStopAndArmed) {
  Rig stopping;
  stopping.to_safe_stop();
  stopping.report.brake_pedal = 1.0;
  stopping.tick();
  EXPECT_EQ(stopping.mode(), Mode::kStandby);
  EXPECT_FALSE(stopping.out.actuation.enable);
  Rig armed;
  armed.to_armed();
  armed.report.accel_pedal = 1.0;
  armed.tick();
  EXPECT_EQ(armed.mode(), Mode::kStandby);
}

TEST(Override, ReEngagingNeedsAnExplicitArm) {
  Rig rig;
  rig.to_engaged();
  rig.report.driver_torque_nm = 5.0;
  rig.tick(rig.current());
  ASSERT_EQ(rig.mode(), Mode::kStandby);
  rig.report.driver_torque_nm = 0.0;
  rig.tick(rig.current(), {Request::kEngage});  // commands keep coming: still no engage
  EXPECT_FALSE(rig.reply().accepted);
  EXPECT_EQ(rig.mode(), Mode::kStandby);
  for (int i = 0; i < 5; ++i) rig.tick(rig.current());
  EXPECT_EQ(rig.mode(), Mode::kStandby);
  EXPECT_FALSE(rig.out.actuation.enable);
  rig.tick(rig.current(), {Request::kArm, Request::kEngage});
  EXPECT_EQ(rig.mode(), Mode::kEngaged);
}

TEST(Override, OverrideBeatsAnEngageInTheSameStep) {
  Rig rig;
  rig.to_armed();
  rig.report.driver_torque_nm = 5.0;
  rig.tick(rig.current(), {Request::kEngage});
  EXPECT_EQ(rig.mode(), Mode::kStandby);
  EXPECT_FALSE(rig.reply().accepted);
}

TEST(Override, DisabledSetpointsMirrorTheCar) {
  Rig rig;
  rig.report.steer_angle_rad = 0.42;
  rig.tick();
  EXPECT_FALSE(rig.out.actuation.enable);
  EXPECT_DOUBLE_EQ(rig.out.actuation.steer_angle_rad, 0.42);
  EXPECT_DOUBLE_EQ(rig.out.actuation.accel_mps2, 0.0);
  EXPECT_EQ(rig.out.actuation.gear, Gear::kNone);
}

}  // namespace
}  // namespace zeus::safety::test
