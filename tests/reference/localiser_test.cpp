// The localiser on a drive whose truth is known: a car on a circle at constant speed, fixes of
// its antenna with white noise at 10 Hz, odometry at 50 Hz; then a jump and a silence.
#include "zeus/reference/localisation/localiser.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace zeus::reference {
namespace {

struct Circle {
  double radius = 30, speed = 6;
  Pose2 at(double t) const {
    const double a = speed * t / radius;
    return {radius * std::sin(a), radius * (1 - std::cos(a)), a};
  }
  double steer(double wheelbase, double characteristic) const {
    const double r = speed / characteristic;
    return std::atan(wheelbase * (1 + r * r) / radius);
  }
};

TEST(Localiser, FollowsACircleWithinTheFixNoise) {
  const Circle c;
  LocaliserConfig config;
  Localiser loc(config, {0, 0, 0});
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.02);
  double sq = 0;
  int n = 0;
  for (int k = 0; k <= 1000; ++k) {  // 20 s
    const double t = k * 0.02;
    loc.odometry(t, c.speed, c.steer(config.wheelbase_m, config.characteristic_speed_mps));
    if (k % 5 == 0) {
      const Pose2 truth = c.at(t);
      const Eigen::Vector2d antenna{truth.x + std::cos(truth.heading) * config.antenna_forward_m,
                                    truth.y + std::sin(truth.heading) * config.antenna_forward_m};
      EXPECT_TRUE(loc.fix(t, antenna + Eigen::Vector2d{noise(rng), noise(rng)}, 0.02));
      loc.velocity(t, {c.speed * std::cos(truth.heading), c.speed * std::sin(truth.heading)});
    }
    if (t > 2) {
      const Pose2 e = loc.pose(t), truth = c.at(t);
      sq += std::pow(e.x - truth.x, 2) + std::pow(e.y - truth.y, 2);
      ++n;
      EXPECT_NEAR(std::remainder(e.heading - truth.heading, 2 * M_PI), 0, 0.02) << t;
    }
  }
  EXPECT_LT(std::sqrt(sq / n), 0.03);
  EXPECT_TRUE(loc.health(20.0).ok);
}

TEST(Localiser, AJumpIsRefusedAndASilenceMakesItStale) {
  Localiser loc({}, {0, 0, 0});
  for (int k = 0; k <= 50; ++k) {
    const double t = k * 0.1;
    loc.odometry(t, 0, 0);
    ASSERT_TRUE(loc.fix(t, {1.0, 0}, 0.02));  // standing, antenna 1 m ahead of the axle
  }
  EXPECT_TRUE(loc.health(5.0).ok) << loc.health(5.0).problem;
  // Three fixes 3 m off: refused, and the estimate says why it cannot be trusted.
  for (int k = 1; k <= 3; ++k) {
    loc.odometry(5 + 0.1 * k, 0, 0);
    EXPECT_FALSE(loc.fix(5 + 0.1 * k, {4.0, 0}, 0.02));
  }
  EXPECT_NEAR(loc.pose(5.3).x, 0.0, 0.01);
  const auto jumped = loc.health(5.3);
  EXPECT_FALSE(jumped.ok);
  EXPECT_NE(jumped.problem.find("jumped"), std::string::npos) << jumped.problem;
  // The GNSS agrees again: healthy. Then silence: stale.
  loc.odometry(5.4, 0, 0);
  EXPECT_TRUE(loc.fix(5.4, {1.0, 0}, 0.02));
  EXPECT_TRUE(loc.health(5.4).ok);
  loc.odometry(6.5, 0, 0);
  const auto stale = loc.health(6.5);
  EXPECT_FALSE(stale.ok);
  EXPECT_NE(stale.problem.find("no usable GNSS fix for 1.10 s"), std::string::npos)
      << stale.problem;
}

// A GNSS that jumps 3 m sideways and stays there while the car drives on: every later fix is
// refused, however long the dead reckoning has run (its variance grows, the gate does not),
// so the estimate keeps to the odometry instead of steering the car onto the jumped position.
TEST(Localiser, AJumpThatStaysIsNeverFollowed) {
  LocaliserConfig config;
  Localiser loc(config, {0, 0, 0});
  const double speed = 8;
  for (int k = 0; k <= 500; ++k) {  // 10 s straight along x, fixes at 10 Hz
    const double t = k * 0.02;
    loc.odometry(t, speed, 0);
    if (k % 5 != 0) continue;
    const bool jumped = t >= 5.0;
    const Eigen::Vector2d antenna{speed * t + config.antenna_forward_m, jumped ? 3.0 : 0.0};
    EXPECT_EQ(loc.fix(t, antenna, 0.3), !jumped) << t;
    const Pose2 e = loc.pose(t);
    EXPECT_NEAR(e.y, 0.0, 0.1) << t;
    EXPECT_NEAR(e.x, speed * t, 0.1) << t;
    if (t >= 5.25) {
      const auto health = loc.health(t);
      EXPECT_FALSE(health.ok) << t;
      EXPECT_NE(health.problem.find("the GNSS jumped"), std::string::npos) << health.problem;
    }
  }
}

}  // namespace
}  // namespace zeus::reference
