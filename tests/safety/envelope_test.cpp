// Each bound at, just below and just above its value (panda-style), on the envelope helpers.
#include "envelope.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace zeus::safety {
namespace {

using detail::AccelBounds;
using detail::ClampLog;

constexpr double kEps = 1e-9;
constexpr double kDt = 0.01;

struct Log {
  Outputs out;
  Counters counters;
  ClampLog log{&out, &counters};
  bool clamped(Bound b) const {
    for (const ClampEvent& e : out.clamps) {
      if (e.bound == b) return true;
    }
    return false;
  }
};

TEST(Envelope, SteerAngleAtBelowAbove) {
  Limits l;
  const double max = l.steer_angle_max_rad;
  for (double target : {max - kEps, max, max + kEps, -max - kEps}) {
    Log g;
    // dt large enough that only the angle bound can bind (rate table at standstill 7 rad/s).
    const double got = detail::limit_steer(l, target, std::copysign(max, target), 0.0, kDt, g.log);
    const bool beyond = std::fabs(target) > max;
    EXPECT_EQ(g.clamped(Bound::kSteerAngle), beyond) << target;
    EXPECT_DOUBLE_EQ(got, beyond ? std::copysign(max, target) : target);
    EXPECT_EQ(g.counters.clamps, beyond ? 1u : 0u);
  }
}

TEST(Envelope, LateralAccelBoundFollowsSpeedSquared) {
  Limits l;
  const double v = 20.0;
  const double bound = detail::steer_envelope_rad(l, v);
  EXPECT_NEAR(v * v * curvature_from_steer(l, bound), l.lat_accel_max_mps2, 1e-9);
  EXPECT_LT(bound, l.steer_angle_max_rad);
  EXPECT_DOUBLE_EQ(detail::steer_envelope_rad(l, 0.0), l.steer_angle_max_rad);
  EXPECT_DOUBLE_EQ(detail::steer_envelope_rad(l, 0.5), l.steer_angle_max_rad);  // angle binds
  for (double target : {bound - 1e-6, bound, bound + 1e-6}) {
    Log g;
    const double got = detail::limit_steer(l, target, target, v, kDt, g.log);
    const bool beyond = target > bound;
    EXPECT_EQ(g.clamped(Bound::kLatAccel), beyond) << target;
    EXPECT_LE(v * v * curvature_from_steer(l, got), l.lat_accel_max_mps2 + 1e-9);
  }
}

TEST(Envelope, SteerRateTableInterpolatesAndHoldsEnds) {
  Limits l;
  l.steer_rate_table = {{2.0, 6.0}, {10.0, 2.0}, {20.0, 1.0}};
  EXPECT_DOUBLE_EQ(max_steer_rate_radps(l, 0.0), 6.0);
  EXPECT_DOUBLE_EQ(max_steer_rate_radps(l, 2.0), 6.0);
  EXPECT_DOUBLE_EQ(max_steer_rate_radps(l, 6.0), 4.0);
  EXPECT_DOUBLE_EQ(max_steer_rate_radps(l, 10.0), 2.0);
  EXPECT_DOUBLE_EQ(max_steer_rate_radps(l, 15.0), 1.5);
  EXPECT_DOUBLE_EQ(max_steer_rate_radps(l, -15.0), 1.5);  // reversing: |speed|
  EXPECT_DOUBLE_EQ(max_steer_rate_radps(l, 20.0), 1.0);
  EXPECT_DOUBLE_EQ(max_steer_rate_radps(l, 40.0), 1.0);
}

TEST(Envelope, SteerRateUpAndDownAtBelowAbove) {
  Limits l;
  const double v = 5.0;  // table: 4 rad/s at 5 m/s
  const double step = max_steer_rate_radps(l, v) * kDt;
  ASSERT_DOUBLE_EQ(step, 0.04);
  l.lat_jerk_max_mps3 = 1e6;  // isolate the rate bound
  for (double sign : {1.0, -1.0}) {
    for (double delta : {step - 1e-6, step, step + 1e-6}) {
      Log g;
      const double last = 0.1;
      const double got = detail::limit_steer(l, last + sign * delta, last, v, kDt, g.log);
      const bool beyond = delta > step + 1e-12;
      EXPECT_EQ(g.clamped(Bound::kSteerRate), beyond) << sign << " " << delta;
      EXPECT_LE(std::fabs(got - last), step + 1e-12);
    }
  }
}

TEST(Envelope, SteerRateIsSpeedScheduled) {
  Limits l;
  l.lat_jerk_max_mps3 = 1e6;
  l.lat_accel_max_mps2 = 1e6;
  Log slow;
  Log fast;
  const double at_0 = detail::limit_steer(l, 1.0, 0.0, 0.0, kDt, slow.log);
  const double at_30 = detail::limit_steer(l, 1.0, 0.0, 30.0, kDt, fast.log);
  EXPECT_DOUBLE_EQ(at_0, 0.07);
  EXPECT_DOUBLE_EQ(at_30, 0.006);
}

TEST(Envelope, LateralJerkAtBelowAbove) {
  Limits l;
  const double v = 25.0;
  l.steer_rate_table = {{0.0, 100.0}};  // isolate the jerk bound
  const double dk = l.lat_jerk_max_mps3 * kDt / (v * v);
  const double last = 0.05;
  const double hi = steer_from_curvature(l, curvature_from_steer(l, last) + dk);
  for (double target : {hi - 1e-7, hi, hi + 1e-7}) {
    Log g;
    const double got = detail::limit_steer(l, target, last, v, kDt, g.log);
    EXPECT_EQ(g.clamped(Bound::kLatJerk), target > hi) << target;
    const double jerk =
        v * v * (curvature_from_steer(l, got) - curvature_from_steer(l, last)) / kDt;
    EXPECT_LE(jerk, l.lat_jerk_max_mps3 + 1e-6);
  }
  Log down;
  const double got = detail::limit_steer(l, -1.0, last, v, kDt, down.log);
  EXPECT_TRUE(down.clamped(Bound::kLatJerk));
  EXPECT_NEAR(v * v * (curvature_from_steer(l, got) - curvature_from_steer(l, last)) / kDt,
              -l.lat_jerk_max_mps3, 1e-6);
}

TEST(Envelope, RateWinsWhenTheBoundMovesAway) {
  // Speed rose: last sent is beyond today's lateral bound; the value moves toward it at the
  // full rate, never jumps.
  Limits l;
  l.lat_jerk_max_mps3 = 1e6;  // isolate the rate bound
  const double v = 20.0;
  const double bound = detail::steer_envelope_rad(l, v);
  const double last = bound + 0.5;
  Log g;
  const double got = detail::limit_steer(l, last, last, v, kDt, g.log);
  EXPECT_LT(got, last);
  EXPECT_GT(got, bound);
  EXPECT_NEAR(last - got, max_steer_rate_radps(l, v) * kDt, 1e-9);
}

AccelBounds normal(const Limits& l) {
  return {l.speed_max_mps, l.jerk_up_max_mps3, l.jerk_down_max_mps3};
}

TEST(Envelope, AccelMaxAndMinAtBelowAbove) {
  Limits l;
  for (double target : {l.accel_max_mps2 - kEps, l.accel_max_mps2, l.accel_max_mps2 + kEps}) {
    Log g;
    const double got = detail::limit_accel(l, normal(l), target, target, 10.0, kDt, g.log);
    EXPECT_EQ(g.clamped(Bound::kAccelMax), target > l.accel_max_mps2) << target;
    EXPECT_LE(got, l.accel_max_mps2);
  }
  for (double target : {l.accel_min_mps2 + kEps, l.accel_min_mps2, l.accel_min_mps2 - kEps}) {
    Log g;
    const double got = detail::limit_accel(l, normal(l), target, target, 10.0, kDt, g.log);
    EXPECT_EQ(g.clamped(Bound::kAccelMin), target < l.accel_min_mps2) << target;
    EXPECT_GE(got, l.accel_min_mps2);
  }
}

TEST(Envelope, JerkUpAndDownAtBelowAbove) {
  Limits l;
  const double up = l.jerk_up_max_mps3 * kDt;
  const double down = l.jerk_down_max_mps3 * kDt;
  for (double d : {up - 1e-6, up, up + 1e-6}) {
    Log g;
    const double got = detail::limit_accel(l, normal(l), d, 0.0, 10.0, kDt, g.log);
    EXPECT_EQ(g.clamped(Bound::kJerkUp), d > up + 1e-12) << d;
    EXPECT_LE(got, up + 1e-12);
  }
  for (double d : {down - 1e-6, down, down + 1e-6}) {
    Log g;
    const double got = detail::limit_accel(l, normal(l), -d, 0.0, 10.0, kDt, g.log);
    EXPECT_EQ(g.clamped(Bound::kJerkDown), d > down + 1e-12) << d;
    EXPECT_GE(got, -down - 1e-12);
  }
}

TEST(Envelope, SpeedCapAtBelowAbove) {
  Limits l;
  const double cap = l.speed_max_mps;
  Log below;
  EXPECT_DOUBLE_EQ(detail::limit_accel(l, normal(l), 1.0, 1.0, cap - 0.01, kDt, below.log), 1.0);
  EXPECT_TRUE(below.out.clamps.empty());
  Log at;
  EXPECT_DOUBLE_EQ(detail::limit_accel(l, normal(l), 1.0, 0.0, cap, kDt, at.log), 0.0);
  EXPECT_TRUE(at.clamped(Bound::kSpeedCap));
  Log above;
  const double got = detail::limit_accel(l, normal(l), 1.0, -0.5, -(cap + 0.01), kDt, above.log);
  EXPECT_DOUBLE_EQ(got, -l.overspeed_decel_mps2);
  EXPECT_TRUE(above.clamped(Bound::kSpeedCap));
}

TEST(Envelope, BrakeBoundsAndRate) {
  Limits l;
  const double max = l.brake_decel_max_mps2;
  for (double target : {max - kEps, max, max + kEps}) {
    Log g;
    EXPECT_LE(detail::limit_brake(l, target, max, kDt, g.log), max);
    EXPECT_EQ(g.clamped(Bound::kBrakeMax), target > max) << target;
  }
  Log negative;
  EXPECT_DOUBLE_EQ(detail::limit_brake(l, -1.0, 0.0, kDt, negative.log), 0.0);
  EXPECT_TRUE(negative.clamped(Bound::kBrakeMin));
  const double step = l.brake_rate_max_mps3 * kDt;
  for (double d : {step - 1e-6, step, step + 1e-6}) {
    Log up;
    EXPECT_LE(detail::limit_brake(l, 1.0 + d, 1.0, kDt, up.log), 1.0 + step + 1e-12);
    EXPECT_EQ(up.clamped(Bound::kBrakeRate), d > step + 1e-12);
    Log dn;
    EXPECT_GE(detail::limit_brake(l, 1.0 - d, 1.0, kDt, dn.log), 1.0 - step - 1e-12);
    EXPECT_EQ(dn.clamped(Bound::kBrakeRate), d > step + 1e-12);
  }
}

TEST(Envelope, GearOnlyAtStandstillWithBrakeHeldAndNoPropulsion) {
  Limits l;
  const double hold = l.brake_hold_decel_mps2;
  struct Case {
    bool standstill;
    double brake;
    double accel;
    Gear expect;
  };
  const Actuation last;  // no shift pending before
  for (const Case& c :
       {Case{true, hold, 0.0, Gear::kReverse}, Case{true, hold + 0.1, -1.0, Gear::kReverse},
        Case{true, hold - 0.01, 0.0, Gear::kDrive}, Case{false, hold, 0.0, Gear::kDrive},
        Case{true, hold, 1e-9, Gear::kDrive}}) {
    Log g;
    Actuation a;
    a.brake_decel_mps2 = c.brake;
    a.accel_mps2 = c.accel;
    EXPECT_EQ(
        detail::limit_gear(l, Gear::kReverse, last, {Gear::kDrive, c.standstill, hold}, a, g.log),
        c.expect);
    EXPECT_EQ(g.clamped(Bound::kGearNotAllowed), c.expect == Gear::kDrive);
    EXPECT_DOUBLE_EQ(a.brake_decel_mps2, c.brake);  // a new request never moves a setpoint
    EXPECT_DOUBLE_EQ(a.accel_mps2, c.accel);
  }
  // The brake frame the ECU holds (an earlier step's) below the hold: no shift yet.
  Log bus;
  Actuation held;
  held.brake_decel_mps2 = hold;
  EXPECT_EQ(
      detail::limit_gear(l, Gear::kReverse, last, {Gear::kDrive, true, hold - 0.01}, held, bus.log),
      Gear::kDrive);
  EXPECT_TRUE(bus.clamped(Bound::kGearNotAllowed));
  // No request, or a request for the gear the car is in: nothing pending, nothing checked.
  Log none;
  Actuation moving;
  EXPECT_EQ(detail::limit_gear(l, Gear::kNone, last, {Gear::kDrive, false}, moving, none.log),
            Gear::kNone);
  EXPECT_EQ(detail::limit_gear(l, Gear::kDrive, last, {Gear::kDrive, false}, moving, none.log),
            Gear::kDrive);
  EXPECT_TRUE(none.out.clamps.empty());
}

TEST(Envelope, APendingShiftHoldsTheBrakeAndKeepsPropulsionOff) {
  Limits l;
  const double hold = l.brake_hold_decel_mps2;
  Actuation last;
  last.gear = Gear::kDrive;  // requested, the car still reports Park
  last.brake_decel_mps2 = hold;
  Log g;
  Actuation a;
  a.brake_decel_mps2 = hold - 0.1;  // the client releases the brake
  a.accel_mps2 = 0.5;               // and asks for propulsion
  EXPECT_EQ(detail::limit_gear(l, Gear::kDrive, last, {Gear::kPark, true, hold}, a, g.log),
            Gear::kDrive);
  EXPECT_DOUBLE_EQ(a.brake_decel_mps2, hold);
  EXPECT_DOUBLE_EQ(a.accel_mps2, 0.0);
  EXPECT_TRUE(g.out.clamps.empty());
  // Rolling with the shift pending: the request falls back to the reported gear.
  Log rolling;
  Actuation b;
  EXPECT_EQ(detail::limit_gear(l, Gear::kDrive, last, {Gear::kPark, false, hold}, b, rolling.log),
            Gear::kPark);
  EXPECT_TRUE(rolling.clamped(Bound::kGearNotAllowed));
  EXPECT_DOUBLE_EQ(b.brake_decel_mps2, hold);  // still braking while it falls back
}

// The split the profile encoders use and the safe stop reasons about.
TEST(Envelope, TheLongitudinalSplitBetweenPowertrainAndBrake) {
  Limits l;
  l.propulsion_min_mps2 = -1.0;
  struct Case {
    double accel, brake, propulsion, friction, decel;
  };
  for (const Case& c : {Case{1.5, 0.0, 1.5, 0.0, -1.5},    // driving
                        Case{-0.5, 0.0, -0.5, 0.0, 0.5},   // regeneration only
                        Case{-2.5, 0.0, -1.0, 1.5, 2.5},   // regeneration, the brake the rest
                        Case{-2.5, 2.0, -1.0, 2.0, 3.0},   // an explicit brake covers it
                        Case{2.0, 4.0, 2.0, 4.0, 2.0}}) {  // brake against propulsion
    Actuation a;
    a.accel_mps2 = c.accel;
    a.brake_decel_mps2 = c.brake;
    EXPECT_DOUBLE_EQ(propulsion_mps2(l, a), c.propulsion) << c.accel << " " << c.brake;
    EXPECT_DOUBLE_EQ(friction_brake_mps2(l, a), c.friction) << c.accel << " " << c.brake;
    EXPECT_DOUBLE_EQ(total_decel_mps2(l, a), c.decel) << c.accel << " " << c.brake;
  }
}

TEST(Envelope, SilentLogRecordsNothing) {
  Limits l;
  ClampLog log = ClampLog::silent();
  EXPECT_DOUBLE_EQ(detail::limit_brake(l, 100.0, 0.0, 1.0, log), l.brake_decel_max_mps2);
}

TEST(Envelope, CurvatureRoundTrip) {
  Limits l;
  for (double steer : {-3.0, -0.1, 0.0, 0.2, 5.0}) {
    EXPECT_NEAR(steer_from_curvature(l, curvature_from_steer(l, steer)), steer, 1e-12);
  }
}

}  // namespace
}  // namespace zeus::safety
