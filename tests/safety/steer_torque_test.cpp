// The steering-torque rule for torque-steered cars (panda's GM limits), through step(): the
// proportional law, max torque, rate up/down per torque frame, driver-torque limiting, and
// zero whenever nothing is actuated. Numbers are gm_global_a's (panda's GM values): kp 150,
// max 300, up 10, down 15 per 20 ms frame, allowance 65, factor 4, 100 units per Nm.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

SteerTorqueLimits gm_torque() {
  SteerTorqueLimits t;
  t.kp_per_rad = 150;
  t.max_torque = 300;
  t.max_rate_up = 10;
  t.max_rate_down = 15;
  t.driver_allowance = 65;
  t.driver_factor = 4;
  t.driver_torque_per_nm = 100;
  t.frame_period_ns = 20 * kMillisecond;  // every second 10 ms step carries a new torque
  return t;
}

// Engaged on a torque-steered rig, steering held at 0 rad: the angle error is only what the
// test puts into the measured angle, so the torque sequence is exact.
class SteerTorque : public ::testing::Test {
 protected:
  void SetUp() override {
    rig.config.limits.steer_torque = gm_torque();
    ASSERT_TRUE(validate(rig.config).ok());
    rig.to_engaged();
    ASSERT_EQ(rig.mode(), Mode::kEngaged);
    ASSERT_EQ(rig.out.actuation.steer_torque, 0.0);
  }

  // One step; returns the torque the step decided, after checking the frame carries it.
  double tick() {
    rig.tick(rig.current());
    const auto frames = decode(rig.out);
    EXPECT_TRUE(frames.has_value());
    if (frames) {
      EXPECT_EQ(frames->steer_torque, rig.out.actuation.steer_torque);
    }
    EXPECT_EQ(rig.state.last_sent.steer_torque, rig.out.actuation.steer_torque);
    return rig.out.actuation.steer_torque;
  }

  // Steps until the next torque frame step (even cycle) and returns its torque.
  double next_frame() {
    if (rig.state.cycle % 2 != 0) {
      const double before = rig.out.actuation.steer_torque;
      EXPECT_EQ(tick(), before) << "held between torque frames";
    }
    return tick();
  }

  void ramp_to(double target) {
    for (int i = 0; i < 100 && rig.out.actuation.steer_torque != target; ++i) next_frame();
    ASSERT_EQ(rig.out.actuation.steer_torque, target);
  }

  Rig rig;
};

TEST_F(SteerTorque, RisesByMaxRateUpPerFrameToMaxTorque) {
  rig.report.steer_angle_rad = -4.0;  // error 4 rad: 600 units wanted, 300 allowed
  std::vector<double> torques;
  for (int i = 0; i < 40; ++i) torques.push_back(next_frame());
  for (int i = 0; i < 30; ++i) EXPECT_EQ(torques[i], 10.0 * (i + 1)) << i;
  for (std::size_t i = 30; i < torques.size(); ++i) EXPECT_EQ(torques[i], 300.0) << i;
  EXPECT_EQ(rig.mode(), Mode::kEngaged);
}

TEST_F(SteerTorque, NegativeTorqueIsSymmetric) {
  rig.report.steer_angle_rad = 4.0;
  EXPECT_EQ(next_frame(), -10.0);
  EXPECT_EQ(next_frame(), -20.0);
  ramp_to(-300.0);
  EXPECT_EQ(next_frame(), -300.0);
  rig.report.steer_angle_rad = 0.0;  // back toward zero at max_rate_down
  EXPECT_EQ(next_frame(), -285.0);
  EXPECT_EQ(next_frame(), -270.0);
}

TEST_F(SteerTorque, ProportionalBelowTheLimits) {
  rig.report.steer_angle_rad = -0.3;  // 150 * 0.3 = 45 units
  EXPECT_EQ(next_frame(), 10.0);
  EXPECT_EQ(next_frame(), 20.0);
  EXPECT_EQ(next_frame(), 30.0);
  EXPECT_EQ(next_frame(), 40.0);
  EXPECT_EQ(next_frame(), 45.0);
  EXPECT_EQ(next_frame(), 45.0);
}

TEST_F(SteerTorque, FallsByMaxRateDownPerFrame) {
  rig.report.steer_angle_rad = -4.0;
  ramp_to(300.0);
  rig.report.steer_angle_rad = 0.0;  // no error: the torque must go, 15 per frame
  std::vector<double> torques;
  for (int i = 0; i < 22; ++i) torques.push_back(next_frame());
  for (int i = 0; i < 20; ++i) EXPECT_EQ(torques[i], 300.0 - 15.0 * (i + 1)) << i;
  EXPECT_EQ(torques[20], 0.0);
  EXPECT_EQ(torques[21], 0.0);
}

TEST_F(SteerTorque, DriverTorqueAgainstUsLimitsIt) {
  rig.report.steer_angle_rad = -4.0;
  ramp_to(300.0);
  // Within the allowance: -0.5 Nm = -50 units, 300 + (65 - 50) * 4 = 360 > 300: no limit.
  rig.report.driver_torque_nm = -0.5;
  EXPECT_EQ(next_frame(), 300.0);
  // -1 Nm: 300 + (65 - 100) * 4 = 160 allowed; reached at max_rate_down, not in one step.
  rig.report.driver_torque_nm = -1.0;
  EXPECT_EQ(next_frame(), 285.0);
  ramp_to(160.0);
  EXPECT_EQ(next_frame(), 160.0);
  // -1.5 Nm: 300 + (65 - 150) * 4 = -40, never past zero: down to 0 and held there.
  rig.report.driver_torque_nm = -1.5;
  EXPECT_EQ(next_frame(), 145.0);
  ramp_to(0.0);
  EXPECT_EQ(next_frame(), 0.0);
  EXPECT_EQ(rig.mode(), Mode::kEngaged);  // 1.5 Nm is below the override threshold
}

TEST_F(SteerTorque, DriverTorqueWithUsDoesNotRaiseTheLimit) {
  rig.report.steer_angle_rad = -4.0;
  rig.report.driver_torque_nm = 2.0;  // helping: the bound stays max_torque
  ramp_to(300.0);
  EXPECT_EQ(next_frame(), 300.0);
}

TEST_F(SteerTorque, NothingActuatedMeansZeroAtOnce) {
  rig.report.steer_angle_rad = -4.0;
  ramp_to(300.0);
  if (rig.state.cycle % 2 != 0) tick();  // to_fault's second step has no torque frame
  rig.to_fault();
  EXPECT_EQ(rig.mode(), Mode::kFault);
  EXPECT_EQ(rig.out.actuation.steer_torque, 0.0);
  EXPECT_EQ(decode(rig.out)->steer_torque, 0.0);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(tick(), 0.0);  // FAULT: error or not, nothing
}

TEST_F(SteerTorque, ArmedAndStandbySendNoTorque) {
  Rig idle;
  idle.config.limits.steer_torque = gm_torque();
  idle.report.steer_angle_rad = -4.0;
  idle.tick();
  EXPECT_EQ(idle.out.actuation.steer_torque, 0.0);
  idle.to_armed();
  EXPECT_EQ(idle.mode(), Mode::kArmed);
  for (int i = 0; i < 4; ++i) {
    idle.tick();
    EXPECT_EQ(idle.out.actuation.steer_torque, 0.0);
    EXPECT_EQ(decode(idle.out)->steer_torque, 0.0);
  }
}

TEST_F(SteerTorque, SafeStopKeepsTheRule) {
  rig.report.steer_angle_rad = -4.0;
  EXPECT_EQ(next_frame(), 10.0);
  rig.tick(rig.current(), {Request::kDisengage});
  ASSERT_EQ(rig.mode(), Mode::kSafeStop);
  EXPECT_EQ(next_frame(), 20.0);
}

TEST_F(SteerTorque, AnUnusableMeasurementLetsGoAtTheRate) {
  rig.report.steer_angle_rad = -4.0;
  ramp_to(300.0);
  rig.report.steer_angle_rad = std::nan("");
  EXPECT_EQ(next_frame(), 285.0);
  rig.report.steer_angle_rad = -4.0;
  rig.report.driver_torque_nm = std::nan("");  // (inf would be an override)
  EXPECT_EQ(next_frame(), 270.0);
}

TEST_F(SteerTorque, ComputedOncePerStepEvenWhenTheStepIsReEncoded) {
  // A TX violation re-encodes the step disabled: the state holds the torque that was sent (0),
  // not a second evaluation of the rule.
  Rig bad;
  bad.config.limits.steer_torque = gm_torque();
  bad.encoder.extra_frame_id = 0x123;
  bad.encoder.bad_only_when_enabled = true;
  bad.to_armed();
  bad.report.steer_angle_rad = -1.0;
  bad.tick(bad.current(), {Request::kEngage});
  EXPECT_EQ(bad.mode(), Mode::kFault);
  EXPECT_EQ(bad.out.actuation.steer_torque, 0.0);
  EXPECT_EQ(bad.state.last_sent.steer_torque, 0.0);
  EXPECT_EQ(decode(bad.out)->steer_torque, 0.0);
}

TEST(SteerTorqueConfig, EachBrokenFieldIsNamed) {
  struct Case {
    const char* expect;
    void (*breakit)(Config&);
  };
  const Case cases[] = {
      {"limits.steer_torque.kp_per_rad: 0",
       [](Config& c) { c.limits.steer_torque->kp_per_rad = 0; }},
      {"limits.steer_torque.max_torque: -1",
       [](Config& c) { c.limits.steer_torque->max_torque = -1; }},
      {"limits.steer_torque.max_rate_up: nan",
       [](Config& c) { c.limits.steer_torque->max_rate_up = NAN; }},
      {"limits.steer_torque.max_rate_down: inf",
       [](Config& c) { c.limits.steer_torque->max_rate_down = INFINITY; }},
      {"limits.steer_torque.driver_allowance: -1 (must be >= 0)",
       [](Config& c) { c.limits.steer_torque->driver_allowance = -1; }},
      {"limits.steer_torque.driver_factor: 0",
       [](Config& c) { c.limits.steer_torque->driver_factor = 0; }},
      {"limits.steer_torque.driver_torque_per_nm: 0",
       [](Config& c) { c.limits.steer_torque->driver_torque_per_nm = 0; }},
      {"limits.steer_torque.frame_period_ns: 0",
       [](Config& c) { c.limits.steer_torque->frame_period_ns = 0; }},
      {"limits.steer_torque.frame_period_ns: 1.5e+07 (must be a whole multiple of period_ns)",
       [](Config& c) { c.limits.steer_torque->frame_period_ns = 15 * kMillisecond; }},
      {"longitudinal.propulsion_min_mps2: 0.5 m/s^2 is outside [-20, 0] m/s^2",
       [](Config& c) { c.limits.propulsion_min_mps2 = 0.5; }},
      {"longitudinal.propulsion_min_mps2: nan m/s^2 is outside [-20, 0] m/s^2",
       [](Config& c) { c.limits.propulsion_min_mps2 = NAN; }},
  };
  for (const Case& c : cases) {
    Config config = make_config(nullptr);
    config.limits.steer_torque = gm_torque();
    ASSERT_TRUE(validate(config).ok());
    c.breakit(config);
    const auto problem = validate(config);
    ASSERT_FALSE(problem.ok()) << c.expect;
    EXPECT_NE(problem.error_message().find(c.expect), std::string::npos) << problem.error_message();
  }
  Config no_allowance = make_config(nullptr);
  no_allowance.limits.steer_torque = gm_torque();
  no_allowance.limits.steer_torque->driver_allowance = 0;
  EXPECT_TRUE(validate(no_allowance).ok());
}

TEST(SteerTorqueOff, ProfilesWithoutItSendNone) {
  Rig rig;
  rig.to_engaged();
  rig.report.steer_angle_rad = -4.0;
  for (int i = 0; i < 4; ++i) {
    rig.tick(rig.current());
    EXPECT_EQ(rig.out.actuation.steer_torque, 0.0);
  }
}

}  // namespace
}  // namespace zeus::safety::test
