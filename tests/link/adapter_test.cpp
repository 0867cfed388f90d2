// Wire command -> safety-core command conversion (pure).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "zeus/link/command_adapter.hpp"
#include "zeus/safety/limits.hpp"

namespace zeus::link {
namespace {

interface::Command wire_command() {
  interface::Command c {};
  c.sequence_number = 42;
  c.steer_mode = zeus_msgs_msg_Command_Constants_STEER_ANGLE;
  c.steer_rad = 0.1;
  c.longitudinal_mode = zeus_msgs_msg_Command_Constants_LONGITUDINAL_ACCEL;
  c.accel_mps2 = 0.5;
  c.brake_fraction = 0.25;
  c.gear = zeus_msgs_msg_Gear_Constants_DRIVE;
  return c;
}

TEST(CommandAdapter, AngleAccelBrakeGear) {
  const auto out = to_safety_command(wire_command(), 1234, AdapterConfig{8.0, 0.0});
  ASSERT_TRUE(out) << out.error_message();
  const auto& c = out.value();
  EXPECT_EQ(c.stamp_ns, 1234);
  EXPECT_EQ(c.sequence, 42u);
  EXPECT_DOUBLE_EQ(c.steer_angle_rad, 0.1);
  EXPECT_DOUBLE_EQ(c.accel_mps2, 0.5);
  EXPECT_DOUBLE_EQ(c.brake_decel_mps2, 2.0);
  EXPECT_EQ(c.gear, safety::Gear::kDrive);
}

TEST(CommandAdapter, GearUnchangedMapsToNone) {
  auto w = wire_command();
  w.gear = interface::kGearUnchanged;
  EXPECT_EQ(to_safety_command(w, 0, {}).value().gear, safety::Gear::kNone);
}

TEST(CommandAdapter, CurvatureNeedsWheelbaseAndSteerRatio) {
  auto w = wire_command();
  w.steer_mode = zeus_msgs_msg_Command_Constants_STEER_CURVATURE;
  w.curvature_1pm = 0.1;
  for (const auto& missing : {AdapterConfig{8.0, 0.0, 16.8}, AdapterConfig{8.0, 2.7, 0.0}}) {
    const auto refused = to_safety_command(w, 0, missing);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error_message().rfind("steer_mode=1: ", 0), 0u) << refused.error_message();
  }
}

// The angle a curvature becomes is the profile's commanded angle (what steer_rad means on the
// wire): the steering-wheel angle on GM (steer_ratio 16.8), the road-wheel angle on zeus_dbw
// (steer_ratio 1). atan(L*k) alone is the road-wheel angle: a GM car would steer 16.8x too little.
TEST(CommandAdapter, CurvatureBecomesTheProfilesCommandedAngle) {
  auto w = wire_command();
  w.steer_mode = zeus_msgs_msg_Command_Constants_STEER_CURVATURE;
  w.curvature_1pm = 0.1;
  const auto gm = to_safety_command(w, 0, AdapterConfig{8.0, 2.6, 16.8});
  ASSERT_TRUE(gm) << gm.error_message();
  EXPECT_NEAR(gm.value().steer_angle_rad, 16.8 * std::atan(0.26), 1e-12);
  const auto road = to_safety_command(w, 0, AdapterConfig{8.0, 2.7, 1.0});
  ASSERT_TRUE(road) << road.error_message();
  EXPECT_NEAR(road.value().steer_angle_rad, std::atan(0.27), 1e-12);
  // ... and the core's own geometry maps that angle back to the commanded curvature.
  safety::Limits limits;
  limits.wheelbase_m = 2.6;
  limits.steer_ratio = 16.8;
  EXPECT_NEAR(safety::curvature_from_steer(limits, gm.value().steer_angle_rad), 0.1, 1e-12);
}

TEST(CommandAdapter, GarbageIsNamed) {
  struct Case {
    const char* field;
    void (*mutate)(interface::Command&);
  };
  const Case cases[] = {
      {"steer_rad",
       [](interface::Command& c) { c.steer_rad = std::numeric_limits<double>::quiet_NaN(); }},
      {"accel_mps2",
       [](interface::Command& c) { c.accel_mps2 = std::numeric_limits<double>::infinity(); }},
      {"brake_fraction", [](interface::Command& c) { c.brake_fraction = 1.5; }},
      {"brake_fraction", [](interface::Command& c) { c.brake_fraction = -0.1; }},
      {"gear", [](interface::Command& c) { c.gear = 0; }},
      {"gear", [](interface::Command& c) { c.gear = 9; }},
      {"steer_mode", [](interface::Command& c) { c.steer_mode = 7; }},
      {"longitudinal_mode", [](interface::Command& c) { c.longitudinal_mode = 1; }},
      {"longitudinal_mode", [](interface::Command& c) { c.longitudinal_mode = 5; }},
  };
  for (const auto& tc : cases) {
    auto w = wire_command();
    tc.mutate(w);
    const auto out = to_safety_command(w, 0, {});
    ASSERT_FALSE(out) << tc.field;
    // "<field>=<value>: why": the field first, then what it held.
    EXPECT_EQ(out.error_message().rfind(std::string(tc.field) + "=", 0), 0u) << out.error_message();
    EXPECT_NE(out.error_message().find(": "), std::string::npos) << out.error_message();
  }
}

// A profile without a gear command (gm_global_a) cannot shift: a command asking for a gear is
// refused, naming the profile, and a command keeping the gear passes.
TEST(CommandAdapter, GearOnAProfileWithoutAGearCommandIsRefused) {
  AdapterConfig config;
  config.vehicle_profile = "gm_global_a";
  config.gear_by_wire = false;
  const auto refused = to_safety_command(wire_command(), 0, config);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error_message().rfind("gear=4: ", 0), 0u) << refused.error_message();
  EXPECT_NE(refused.error_message().find("gm_global_a has no gear command"), std::string::npos)
      << refused.error_message();
  auto keep = wire_command();
  keep.gear = interface::kGearUnchanged;
  EXPECT_TRUE(to_safety_command(keep, 0, config));
}

TEST(CommandAdapter, CapabilitiesFollowTheProfile) {
  AdapterConfig gm{8.0, 2.6, 16.8};
  gm.gear_by_wire = false;
  const Capabilities can = capabilities(gm);
  EXPECT_FALSE(can.gear_by_wire);
  EXPECT_TRUE(can.curvature_steering);
  EXPECT_FALSE(can.torque_longitudinal);
  EXPECT_TRUE(capabilities(AdapterConfig{}).gear_by_wire);
  EXPECT_FALSE(capabilities(AdapterConfig{}).curvature_steering);
}

}  // namespace
}  // namespace zeus::link
