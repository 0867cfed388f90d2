// Commands through step(): garbage rejected and counted, watchdog at exact 100 ms boundaries,
// clamps reported, rates relative to the last sent setpoint.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Command, NonFiniteFieldsAreRejectedAndCounted) {
  struct Case {
    CommandField field;
    double steer, accel, brake;
  };
  for (const Case& c :
       {Case{CommandField::kSteerAngle, kNaN, 0, 0}, Case{CommandField::kSteerAngle, -kInf, 0, 0},
        Case{CommandField::kAccel, 0, kInf, 0}, Case{CommandField::kAccel, 0, kNaN, 0},
        Case{CommandField::kBrake, 0, 0, kNaN}}) {
    Rig rig;
    rig.to_engaged();
    Command bad = rig.command(c.steer, c.accel, c.brake);
    bad.sequence = 42;
    rig.tick(bad);
    ASSERT_TRUE(rig.out.rejected.has_value());
    EXPECT_EQ(rig.out.rejected->field, c.field);
    EXPECT_EQ(rig.out.rejected->sequence, 42u);
    EXPECT_EQ(rig.state.counters.commands_rejected, 1u);
    EXPECT_TRUE(std::isfinite(rig.out.actuation.steer_angle_rad));
    EXPECT_TRUE(std::isfinite(rig.out.actuation.accel_mps2));
    EXPECT_EQ(rig.mode(), Mode::kEngaged);  // the last good command is still fresh
  }
}

TEST(Command, UnknownGearIsRejected) {
  Rig rig;
  rig.to_engaged();
  rig.tick(rig.command(0, 0, 0, static_cast<Gear>(9)));
  ASSERT_TRUE(rig.out.rejected.has_value());
  EXPECT_EQ(rig.out.rejected->field, CommandField::kGear);
  EXPECT_DOUBLE_EQ(rig.out.rejected->value, 9.0);
}

TEST(Command, FutureAndOutOfOrderStampsAreRejected) {
  Rig rig;
  rig.to_engaged();
  rig.tick(rig.command(0, 0, 0, Gear::kNone, kPeriod + 1));  // 1 ns in the future
  ASSERT_TRUE(rig.out.rejected.has_value());
  EXPECT_EQ(rig.out.rejected->field, CommandField::kStamp);
  Command old = rig.command(0, 0);
  old.stamp_ns = rig.state.last_command->stamp_ns - 1;
  rig.tick(old);
  ASSERT_TRUE(rig.out.rejected.has_value());
  EXPECT_EQ(rig.out.rejected->field, CommandField::kStamp);
  Command same = rig.command(0, 0);
  same.stamp_ns = rig.state.last_command->stamp_ns;  // a duplicate is harmless
  rig.tick(same);
  EXPECT_FALSE(rig.out.rejected.has_value());
}

TEST(Command, RejectedCommandsDoNotFeedTheWatchdog) {
  Rig rig;
  rig.to_engaged();
  for (int i = 0; i < 10; ++i) {
    rig.tick(rig.command(kNaN, 0));
    EXPECT_EQ(rig.mode(), Mode::kEngaged) << i;
  }
  rig.tick(rig.command(kNaN, 0));  // 110 ms since the last good one
  EXPECT_EQ(rig.mode(), Mode::kSafeStop);
  EXPECT_EQ(rig.state.counters.command_timeouts, 1u);
}

TEST(Command, WatchdogExactlyAtTheTimeout) {
  for (TimeNs extra : {TimeNs{-1}, TimeNs{0}, TimeNs{1}}) {
    Rig rig;
    rig.to_engaged();
    const TimeNs last = rig.state.last_command->stamp_ns;
    rig.tick(std::nullopt, {}, rig.config.limits.command_timeout_ns + extra);
    EXPECT_EQ(rig.out.command_age_ns, rig.now_ns - last);
    EXPECT_EQ(rig.out.command_fresh, extra <= 0) << extra;
    EXPECT_EQ(rig.mode(), extra <= 0 ? Mode::kEngaged : Mode::kSafeStop) << extra;
    ASSERT_TRUE(rig.out.actuation.enable);  // safe stop still actuates: it brakes
    if (extra > 0) {
      ASSERT_TRUE(rig.out.transition.has_value());
      EXPECT_EQ(rig.out.transition->event, Event::kCommandTimeout);
      EXPECT_LT(rig.out.actuation.accel_mps2, 0.0);  // already ramping down, same step
    }
  }
}

TEST(Command, WatchdogCountsFromTheLastCommandNotTheLastStep) {
  Rig rig;
  rig.to_engaged();
  for (int i = 0; i < 10; ++i) rig.tick();  // 100 ms of silence: still fresh
  EXPECT_EQ(rig.mode(), Mode::kEngaged);
  rig.tick(std::nullopt, {}, 1);
  EXPECT_EQ(rig.mode(), Mode::kSafeStop);
}

TEST(Command, ClampsAreReportedWithTheBoundAndValues) {
  Rig rig;
  rig.to_engaged();
  rig.tick(rig.command(100.0, 10.0, 0.0));
  std::vector<Bound> bounds;
  for (const ClampEvent& e : rig.out.clamps) bounds.push_back(e.bound);
  EXPECT_EQ(bounds, (std::vector<Bound>{Bound::kSteerAngle, Bound::kSteerRate, Bound::kAccelMax,
                                        Bound::kJerkUp}));
  EXPECT_DOUBLE_EQ(rig.out.clamps[0].requested, 100.0);
  EXPECT_DOUBLE_EQ(rig.out.clamps[0].applied, rig.config.limits.steer_angle_max_rad);
  EXPECT_EQ(rig.state.counters.clamps, 4u);
}

TEST(Command, RatesAreRelativeToTheLastSentSetpoint) {
  Rig rig;
  rig.to_engaged();
  const double step = max_steer_rate_radps(rig.config.limits, 0.0) * 0.01;
  for (int i = 1; i <= 5; ++i) {
    rig.tick(rig.command(1.0, 0.0));
    EXPECT_NEAR(rig.out.actuation.steer_angle_rad, i * step, 1e-12);
  }
  // The measured angle lagging behind does not change what the next step may send.
  rig.report.steer_angle_rad = -0.5;
  rig.tick(rig.command(1.0, 0.0));
  EXPECT_NEAR(rig.out.actuation.steer_angle_rad, 6 * step, 1e-12);
}

TEST(Command, EngagingStartsFromTheMeasuredSteering) {
  Rig rig;
  rig.report.steer_angle_rad = 0.3;
  rig.to_armed();
  rig.tick(rig.command(-1.0, 0.0), {Request::kEngage});
  const double step = max_steer_rate_radps(rig.config.limits, 0.0) * 0.01;
  EXPECT_NEAR(rig.out.actuation.steer_angle_rad, 0.3 - step, 1e-12);
}

TEST(Command, ALateStepDoesNotAllowABiggerJump) {
  Rig rig;
  rig.to_engaged();
  rig.tick(rig.command(1.0, 0.0, 0.0, Gear::kNone, 50 * kMillisecond), {}, 50 * kMillisecond);
  const double step = max_steer_rate_radps(rig.config.limits, 0.0) * 0.01;
  EXPECT_NEAR(rig.out.actuation.steer_angle_rad, step, 1e-12);
}

TEST(Command, GearChangeThroughStep) {
  Rig rig;
  rig.to_engaged();
  rig.tick(rig.command(0.0, 0.0, 0.0, Gear::kReverse));  // brake not held yet
  EXPECT_EQ(rig.out.actuation.gear, Gear::kDrive);       // the reported gear: no shift
  ASSERT_FALSE(rig.out.clamps.empty());
  EXPECT_EQ(rig.out.clamps[0].bound, Bound::kGearNotAllowed);
  for (int i = 0; i < 30 && rig.out.actuation.gear != Gear::kReverse; ++i) {
    rig.tick(rig.command(0.0, 0.0, 2.0, Gear::kReverse));
  }
  EXPECT_EQ(rig.out.actuation.gear, Gear::kReverse);
  EXPECT_GE(rig.out.actuation.brake_decel_mps2, rig.config.limits.brake_hold_decel_mps2);
  EXPECT_TRUE(rig.out.actuation.brake_hold);
}

TEST(Command, DeadlineOverrunsAreCounted) {
  Rig rig;
  rig.overruns = 2;
  rig.tick();
  rig.tick();
  EXPECT_EQ(rig.state.counters.deadline_overruns, 4u);
}

TEST(Command, ClockGoingBackwardsFaults) {
  Rig rig;
  rig.tick();
  rig.tick(std::nullopt, {}, -1);
  EXPECT_EQ(rig.mode(), Mode::kFault);
  EXPECT_TRUE(rig.state.latched.has(Fault::kClockBackwards));
}

TEST(Command, RequestsBeyondTheCapacityAreCountedNotServed) {
  Rig rig;
  std::vector<Request> many(kMaxRequestsPerStep + 3, Request::kDisarm);
  rig.tick(std::nullopt, many);
  EXPECT_EQ(rig.out.replies.size(), kMaxRequestsPerStep);
  EXPECT_EQ(rig.state.counters.requests_refused, kMaxRequestsPerStep + 3);
}

}  // namespace
}  // namespace zeus::safety::test
