// The checker's defaults for limits a profile leaves out must be the safety core's: the one
// place this test directory looks at the product's code, to keep the two in step.
#include <gtest/gtest.h>

#include "zeus/envelope/profile.hpp"
#include "zeus/safety/limits.hpp"

namespace zeus::envelope {
namespace {

TEST(EnvelopeDefaults, AreTheSafetyCoresLimitsDefaults) {
  const EnvelopeLimits ours;
  const safety::Limits core;
  EXPECT_EQ(ours.wheelbase_m, core.wheelbase_m);
  EXPECT_EQ(ours.steer_ratio, core.steer_ratio);
  EXPECT_EQ(ours.steer_angle_max_rad, core.steer_angle_max_rad);
  ASSERT_EQ(ours.steer_rate_table.size(), core.steer_rate_table.size());
  for (std::size_t i = 0; i < ours.steer_rate_table.size(); ++i) {
    EXPECT_EQ(ours.steer_rate_table[i].first, core.steer_rate_table[i].speed_mps);
    EXPECT_EQ(ours.steer_rate_table[i].second, core.steer_rate_table[i].max_rate_radps);
  }
  EXPECT_EQ(ours.lat_accel_max_mps2, core.lat_accel_max_mps2);
  EXPECT_EQ(ours.lat_jerk_max_mps3, core.lat_jerk_max_mps3);
  EXPECT_EQ(ours.accel_max_mps2, core.accel_max_mps2);
  EXPECT_EQ(ours.accel_min_mps2, core.accel_min_mps2);
  EXPECT_EQ(ours.jerk_up_max_mps3, core.jerk_up_max_mps3);
  EXPECT_EQ(ours.jerk_down_max_mps3, core.jerk_down_max_mps3);
  EXPECT_EQ(ours.speed_max_mps, core.speed_max_mps);
  EXPECT_EQ(ours.overspeed_decel_mps2, core.overspeed_decel_mps2);
  EXPECT_EQ(ours.brake_decel_max_mps2, core.brake_decel_max_mps2);
  EXPECT_EQ(ours.brake_rate_max_mps3, core.brake_rate_max_mps3);
  EXPECT_EQ(ours.standstill_speed_mps, core.standstill_speed_mps);
  EXPECT_EQ(ours.brake_hold_decel_mps2, core.brake_hold_decel_mps2);
  EXPECT_EQ(ours.safe_stop_jerk_mps3, core.safe_stop_jerk_mps3);
}

}  // namespace
}  // namespace zeus::envelope
