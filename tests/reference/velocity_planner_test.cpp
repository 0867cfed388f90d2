// The velocity planner: plans as constant-acceleration pieces inside the comfort envelope,
// stops 0-30 cm before lines (followed ideally and by the controller on the bicycle model), and
// the stop-sign, red-light and pedestrian rules over time.
#include "zeus/reference/planning/velocity_planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "zeus/reference/control/nmpc.hpp"
#include "zeus/reference/control/timed_reference.hpp"

namespace zeus::reference {
namespace {

void expect_within_envelope(const VelocityPlannerConfig& c, const SpeedProfile& p, double limit) {
  for (const SpeedPiece& piece : p.pieces()) {
    EXPECT_LE(piece.accel, c.comfort_accel + 1e-9);
    EXPECT_GE(piece.accel, -c.max_decel - 1e-9);
    EXPECT_LE(piece.v0, limit + 1e-6);
    EXPECT_LE(piece_end(piece).v, limit + 1e-6);
  }
}

TEST(PlanSpeed, StopsAtTheEndWithComfortableBraking) {
  const VelocityPlannerConfig c;
  const SpeedProfile p = plan_speed(c, 0, 8, 100, true, {});
  expect_within_envelope(c, p, c.max_speed);
  const Kinematics end = piece_end(p.pieces().back());
  EXPECT_NEAR(end.s, 100, 1e-6);
  EXPECT_NEAR(end.v, 0, 1e-6);
  // Accelerate to the limit, cruise, brake at exactly the comfortable rate.
  ASSERT_EQ(p.pieces().size(), 3u);
  EXPECT_NEAR(p.pieces()[0].accel, c.comfort_accel, 1e-9);
  EXPECT_NEAR(p.pieces()[1].accel, 0, 1e-9);
  EXPECT_NEAR(p.pieces()[2].accel, -c.comfort_decel, 1e-9);
  EXPECT_NEAR(p.pieces()[1].v0, c.max_speed, 1e-6);
}

TEST(PlanSpeed, ShortStopNeedsHarderBrakingUpToTheMaximum) {
  const VelocityPlannerConfig c;
  const SpeedProfile p = plan_speed(c, 0, 10, 20, true, {});
  ASSERT_EQ(p.pieces().size(), 1u);
  EXPECT_NEAR(p.pieces()[0].accel, -2.5, 1e-9);  // v^2 / 2d
  EXPECT_NEAR(piece_end(p.pieces()[0]).s, 20, 1e-6);
}

TEST(PlanSpeed, SpeedZonesAreReachedAtOrBelowTheirLimit) {
  const VelocityPlannerConfig c;
  const std::vector<SpeedLimitZone> zones{{50, 100, 4}, {250, 300, 6}};
  const SpeedProfile p = plan_speed(c, 0, 0, 400, true, zones);
  expect_within_envelope(c, p, c.max_speed);
  for (double s = 0; s <= 400; s += 0.5) {
    double limit = c.max_speed;
    for (const SpeedLimitZone& z : zones)
      if (s >= z.s_begin && s < z.s_end) limit = z.limit;
    EXPECT_LE(p.speed_at(s), limit + 1e-6) << "s = " << s;
  }
  EXPECT_NEAR(p.speed_at(75), 4, 1e-6);  // the limit is used, not undershot
  EXPECT_NEAR(p.speed_at(275), 6, 1e-6);
  EXPECT_NEAR(p.speed_at(175), c.max_speed, 1e-6);
}

TEST(PlanSpeed, FasterThanTheLimitBrakesIntoIt) {
  const VelocityPlannerConfig c;
  const SpeedProfile p = plan_speed(c, 0, 9, 200, true, {{0, 200, 5}});
  EXPECT_NEAR(p.pieces().front().v0, 9, 1e-9);
  EXPECT_NEAR(p.pieces().front().accel, -c.comfort_decel, 1e-9);
  EXPECT_NEAR(p.speed_at(50), 5, 1e-6);
}

// Follows the plan exactly, replanning every tick.
struct IdealCar {
  double s = 0, v = 0, t = 0;
  void follow(VelocityPlanner& planner, VelocityPlanInput in, double dt) {
    in.now = t;
    in.s = s;
    in.speed = v;
    const VelocityPlan plan = planner.plan(in);
    const Kinematics k = plan.profile.at_time(dt);
    s = k.s;
    v = k.v;
    t += dt;
  }
};

TEST(VelocityPlanner, StopSignWaitsThenGoes) {
  VelocityPlanner planner({});
  VelocityPlanInput in;
  in.path_length = 200;
  in.stops = {{7, StopKind::kStopSign, 50}};
  IdealCar car{0, 8, 0};
  double stood_from = -1, left_at = -1;
  for (int i = 0; i < 400 && left_at < 0; ++i) {
    car.follow(planner, in, 0.1);
    if (car.v < 0.01 && stood_from < 0 && car.s > 40) {
      stood_from = car.t;
      EXPECT_GE(car.s, 50 - 0.30);
      EXPECT_LE(car.s, 50.0);
    }
    if (stood_from >= 0 && car.s > 50.5) left_at = car.t;
  }
  ASSERT_GE(stood_from, 0) << "never stopped";
  ASSERT_GE(left_at, 0) << "never left the stop sign";
  EXPECT_GE(left_at - stood_from, planner.config().stop_sign_wait);
  EXPECT_LT(left_at - stood_from, planner.config().stop_sign_wait + 3);
}

TEST(VelocityPlanner, RedLightHoldsUntilGreen) {
  VelocityPlanner planner({});
  VelocityPlanInput red;
  red.path_length = 200;
  red.stops = {{3, StopKind::kRedLight, 60}};
  IdealCar car{0, 6, 0};
  for (int i = 0; i < 300; ++i) car.follow(planner, red, 0.1);
  EXPECT_NEAR(car.v, 0, 1e-6);
  EXPECT_GE(car.s, 60 - 0.30);
  EXPECT_LE(car.s, 60.0);
  VelocityPlanInput green = red;
  green.stops.clear();
  for (int i = 0; i < 100; ++i) car.follow(planner, green, 0.1);
  EXPECT_GT(car.s, 65);
}

TEST(VelocityPlanner, RedLightTooCloseToStopForIsSkipped) {
  VelocityPlanner planner({});
  VelocityPlanInput in;
  in.path_length = 200;
  in.speed = 10;
  in.s = 0;
  in.stops = {{3, StopKind::kRedLight, 5}};
  const VelocityPlan plan = planner.plan(in);
  ASSERT_EQ(plan.skipped.size(), 1u);
  EXPECT_EQ(plan.stop->kind, StopKind::kPathEnd);
}

TEST(VelocityPlanner, StandingPedestrianIsPassedAfterTheTimeout) {
  VelocityPlanner planner({});
  VelocityPlanInput in;
  in.path_length = 200;
  in.pedestrians = {{42, 40, false}};
  IdealCar car{0, 6, 0};
  double stood_from = -1, passed_at = -1;
  for (int i = 0; i < 400 && passed_at < 0; ++i) {
    car.follow(planner, in, 0.1);
    if (car.v < 0.01 && stood_from < 0) {
      stood_from = car.t;
      EXPECT_NEAR(car.s, 40 - planner.config().pedestrian_clearance, 1e-3);
    }
    if (car.s > 40) passed_at = car.t;
  }
  ASSERT_GE(stood_from, 0);
  ASSERT_GE(passed_at, 0);
  EXPECT_GE(passed_at - stood_from, planner.config().pedestrian_timeout);
}

// A limit posted late (a person seen at the edge of the sensor's range) is braked into harder
// than comfortable, never beyond max_decel, and the car is at it where it begins.
TEST(PlanSpeed, ALateLimitIsBrakedIntoHarderUpToTheMaximum) {
  const VelocityPlannerConfig c;
  const SpeedProfile p = plan_speed(c, 0, 8, 200, true, {{12, 40, 3}});
  EXPECT_LE(p.speed_at(12), 3 + 1e-6);
  EXPECT_NEAR(p.pieces().front().accel, -(64 - 9) / 24.0, 1e-6);
  expect_within_envelope(c, p, c.max_speed);
  // Beyond max_decel: braked at max_decel, entering above the limit.
  const SpeedProfile q = plan_speed(c, 0, 8, 200, true, {{4, 40, 3}});
  EXPECT_NEAR(q.pieces().front().accel, -c.max_decel, 1e-9);
}

// Standing for something else just before a standing pedestrian's pseudo-obstacle (another
// pedestrian crossing) counts as waiting for them too.
TEST(VelocityPlanner, StandingNearAStandingPedestrianCountsAsWaiting) {
  VelocityPlanner planner({});
  VelocityPlanInput in;
  in.path_length = 200;
  in.s = 30;
  in.speed = 0;
  in.pedestrians = {{7, 37, false}};  // its stop point 3 m ahead
  for (double t = 0; t < planner.config().pedestrian_timeout - 0.05; t += 0.1) {
    in.now = t;
    EXPECT_EQ(planner.plan(in).stop->kind, StopKind::kPedestrian) << t;
  }
  in.now = planner.config().pedestrian_timeout + 0.1;
  EXPECT_EQ(planner.plan(in).stop->kind, StopKind::kPathEnd);
  // Farther back it does not.
  VelocityPlanner other({});
  in.s = 20;
  for (double t = 0; t < 10; t += 0.1) in.now = t, other.plan(in);
  EXPECT_EQ(other.plan(in).stop->kind, StopKind::kPedestrian);
}

TEST(VelocityPlanner, MovingPedestrianHoldsTheCar) {
  VelocityPlanner planner({});
  VelocityPlanInput in;
  in.path_length = 200;
  in.pedestrians = {{42, 40, true}};
  IdealCar car{0, 6, 0};
  for (int i = 0; i < 300; ++i) car.follow(planner, in, 0.1);
  EXPECT_NEAR(car.v, 0, 1e-6);
  EXPECT_LE(car.s, 40 - planner.config().pedestrian_clearance + 1e-3);
}

// The planner, the timed reference and the controller on the bicycle model together: the car
// comes to rest 0-30 cm before the line, inside the acceleration and jerk limits.
TEST(VelocityPlannerWithNmpc, StopsZeroToThirtyCentimetresBeforeTheLine) {
  for (const double line : {25.0, 40.0, 63.0}) {
    SCOPED_TRACE(line);
    NmpcConfig mc;
    Nmpc nmpc(mc);
    VelocityPlanner planner({});
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i <= 100; ++i) pts.emplace_back(i, 0.0);
    const Path path(pts);
    VehicleState x{0, 0.2, 0, 7};
    ControlInput applied{0, 0};
    double t = 0, prev_accel = 0, worst_jerk = 0, worst_accel = 0;
    for (int i = 0; i < 300; ++i, t += mc.dt) {
      VelocityPlanInput in;
      in.now = t;
      in.s = path.project({x.x, x.y}).s;
      in.speed = x.speed;
      in.path_length = path.length();
      in.stops = {{1, StopKind::kStopLine, line}};
      const VelocityPlan plan = planner.plan(in);
      NmpcProblem problem;
      problem.time = t;
      problem.x0 = x;
      problem.previous = applied;
      problem.reference = timed_reference(path, plan.profile, {t, t, mc.horizon, mc.dt});
      const NmpcSolution sol = nmpc.solve(problem);
      ASSERT_NE(sol.status, NmpcStatus::kQpFailed) << "step " << i;
      applied = sol.inputs.front();
      worst_jerk = std::max(worst_jerk, std::abs(applied.accel - prev_accel) / mc.dt);
      worst_accel = std::max(worst_accel, std::abs(applied.accel));
      prev_accel = applied.accel;
      x = as_state(
          bicycle_step<double>(as_array(x), {applied.accel, applied.steer}, mc.wheelbase_m, mc.dt));
      // The model's speed floor: a standing car does not roll backwards under braking.
      if (x.speed < 0) x.speed = 0;
    }
    EXPECT_LT(x.speed, 0.05);
    EXPECT_LE(x.x, line);
    EXPECT_GE(x.x, line - 0.30);
    EXPECT_LE(worst_jerk, mc.limits.jerk_max + 1e-6);
    EXPECT_LE(worst_accel, std::max(-mc.limits.accel_min, mc.limits.accel_max) + 1e-6);
    EXPECT_LT(std::abs(x.y), 0.05);
  }
}

}  // namespace
}  // namespace zeus::reference
