// The simulated car's physics: actuator limits, lags, gear logic, motion.
#include <gtest/gtest.h>

#include <cmath>

#include "zeus/sim_vehicle/vehicle_model.hpp"

namespace zeus::sim_vehicle {
namespace {

ActuatorRequest drive_request(double accel) {
  ActuatorRequest r;
  r.long_active = true;
  r.accel_mps2 = accel;
  return r;
}

VehicleModel moving_model(double speed_mps, Gear gear = Gear::kDrive) {
  VehicleModel model;
  auto s = model.state();
  s.gear = gear;
  s.speed_mps = speed_mps;
  model.set_state(s);
  return model;
}

TEST(VehicleModel, SteeringFollowsAtTheRateLimitThenSettles) {
  VehicleModel model;
  ActuatorRequest r;
  r.steer_active = true;
  r.steer_angle_rad = 0.4;
  r.steer_rate_limit_radps = 0.2;
  model.step(r, {}, 1.0);
  // Rate-limited setpoint reached 0.2 rad after 1 s; the lag keeps the wheel a little behind.
  EXPECT_NEAR(model.state().steer_rad, 0.2, 0.02);
  EXPECT_LT(model.state().steer_rad, 0.2);
  for (int i = 0; i < 100; ++i) {
    model.step(r, {}, 0.01);
    EXPECT_LE(std::abs(model.state().steer_rate_radps), 0.2 + 1e-9);
  }
  model.step(r, {}, 2.0);
  EXPECT_NEAR(model.state().steer_rad, 0.4, 1e-3);
}

TEST(VehicleModel, SteeringNeverPassesTheMechanicalStop) {
  VehicleModel model;
  ActuatorRequest r;
  r.steer_active = true;
  r.steer_angle_rad = 5.0;
  model.step(r, {}, 5.0);
  EXPECT_LE(model.state().steer_rad, model.params().max_steer_rad + 1e-12);
}

TEST(VehicleModel, ReleasedSteeringHoldsAndTheDriverCanTurnIt) {
  VehicleModel model;
  model.step({}, {}, 1.0);
  EXPECT_EQ(model.state().steer_rad, 0.0);
  DriverInput driver;
  driver.steer_torque_nm = 4.0;
  model.step({}, driver, 0.5);
  EXPECT_GT(model.state().steer_rad, 0.05);
}

TEST(VehicleModel, PropulsionHasADelay) {
  auto model = moving_model(0.0);
  model.step(drive_request(2.0), {}, 0.05);  // inside the 80 ms dead time
  EXPECT_EQ(model.state().speed_mps, 0.0);
  model.step(drive_request(2.0), {}, 1.5);
  EXPECT_GT(model.state().speed_mps, 1.0);
  EXPECT_LT(model.state().speed_mps, 3.0);  // lag + delay: less than 2 m/s^2 * 1.55 s
}

TEST(VehicleModel, BrakesStopTheCarButNeverReverseIt) {
  auto model = moving_model(5.0);
  ActuatorRequest r;
  r.brake_active = true;
  r.brake_decel_mps2 = 4.0;
  model.step(r, {}, 5.0);
  EXPECT_EQ(model.state().speed_mps, 0.0);
  EXPECT_TRUE(model.at_standstill());
}

TEST(VehicleModel, ReverseDrivesBackwards) {
  auto model = moving_model(0.0, Gear::kReverse);
  model.step(drive_request(1.0), {}, 2.0);
  EXPECT_LT(model.state().speed_mps, -0.5);
  EXPECT_LT(model.state().x_m, 0.0);
}

TEST(VehicleModel, ParkIsRefusedWhileMovingAndAcceptedAtStandstill) {
  auto model = moving_model(3.0);
  ActuatorRequest r;
  r.gear_request = Gear::kPark;
  model.step(r, {}, 0.01);
  EXPECT_EQ(model.state().gear, Gear::kDrive);
  EXPECT_TRUE(model.state().gear_rejected);
  EXPECT_EQ(model.state().gear_reject_reason, 1);
  r.brake_active = true;
  r.brake_decel_mps2 = 3.0;
  model.step(r, {}, 3.0);
  EXPECT_EQ(model.state().gear, Gear::kPark);
  EXPECT_EQ(model.state().speed_mps, 0.0);
}

TEST(VehicleModel, OtherGearChangesNeedTheBrakeHeld) {
  auto model = moving_model(0.0, Gear::kPark);
  ActuatorRequest r;
  r.gear_request = Gear::kDrive;
  model.step(r, {}, 0.05);
  EXPECT_EQ(model.state().gear, Gear::kPark);
  EXPECT_EQ(model.state().gear_reject_reason, 2);
  r.brake_hold = true;
  model.step(r, {}, 0.05);
  EXPECT_EQ(model.state().gear, Gear::kDrive);
}

TEST(VehicleModel, ParkHoldsAgainstPropulsion) {
  auto model = moving_model(0.0, Gear::kPark);
  DriverInput driver;
  driver.accel_pedal_pct = 100.0;
  model.step({}, driver, 2.0);
  EXPECT_EQ(model.state().speed_mps, 0.0);
}

TEST(VehicleModel, BicycleYawRateMatchesGeometryAtLowSpeed) {
  auto model = moving_model(2.0);
  ActuatorRequest r = drive_request(0.05);  // about what resistance takes
  r.steer_active = true;
  r.steer_angle_rad = 0.1;
  model.step(r, {}, 2.0);
  const auto& s = model.state();
  const double v = s.speed_mps;
  const double expected = v * std::tan(s.steer_rad) / model.params().wheelbase_m;
  EXPECT_NEAR(s.yaw_rate_radps, expected, 0.02 * std::abs(expected));
  EXPECT_GT(s.y_m, 0.0);  // left turn
}

TEST(VehicleModel, UndersteerReducesYawGainAtSpeed) {
  auto slow = moving_model(5.0);
  auto fast = moving_model(25.0);
  ActuatorRequest r;
  r.steer_active = true;
  r.steer_angle_rad = 0.02;
  slow.step(r, {}, 1.0);
  fast.step(r, {}, 1.0);
  const double slow_gain = slow.state().yaw_rate_radps / slow.state().speed_mps;
  const double fast_gain = fast.state().yaw_rate_radps / fast.state().speed_mps;
  EXPECT_LT(fast_gain, 0.6 * slow_gain);
}

TEST(VehicleModel, IgnoresNonFiniteTimeSteps) {
  auto model = moving_model(3.0);
  model.step(drive_request(1.0), {}, std::nan(""));
  model.step(drive_request(1.0), {}, -1.0);
  EXPECT_EQ(model.state().speed_mps, 3.0);
}

}  // namespace
}  // namespace zeus::sim_vehicle
