// Driver health -> configured reaction: ignore / warn / slow / safe-stop.
#include <gtest/gtest.h>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

using zeus::hal::HealthStatus;

Rig with_rules(std::vector<HealthRule> rules) {
  Rig rig;
  rig.config.limits.health_rules = std::move(rules);
  for (const HealthRule& r : rig.config.limits.health_rules) {
    rig.health.push_back(health_of(r.sensor, HealthStatus::kOk));
  }
  return rig;
}

TEST(Health, ReactionPerStatus) {
  struct Case {
    HealthReaction rule;
    HealthStatus status;
    HealthReaction expect;
  };
  for (const Case& c : {
           Case{HealthReaction::kSafeStop, HealthStatus::kOk, HealthReaction::kIgnore},
           Case{HealthReaction::kSafeStop, HealthStatus::kDegraded, HealthReaction::kWarn},
           Case{HealthReaction::kIgnore, HealthStatus::kDegraded, HealthReaction::kIgnore},
           Case{HealthReaction::kSlow, HealthStatus::kStale, HealthReaction::kSlow},
           Case{HealthReaction::kWarn, HealthStatus::kDead, HealthReaction::kWarn},
           Case{HealthReaction::kIgnore, HealthStatus::kDead, HealthReaction::kIgnore},
       }) {
    Rig rig = with_rules({{"lidar", c.rule}});
    rig.health[0].status = c.status;
    rig.tick();
    EXPECT_EQ(rig.out.health_reaction, c.expect)
        << to_string(c.rule) << " " << zeus::hal::to_string(c.status);
    EXPECT_EQ(rig.out.health_rule, c.expect == HealthReaction::kIgnore ? -1 : 0);
  }
}

TEST(Health, WorstReactionWinsAndNamesItsRule) {
  Rig rig = with_rules({{"gnss", HealthReaction::kWarn},
                        {"lidar", HealthReaction::kSlow},
                        {"camera", HealthReaction::kWarn}});
  for (auto& h : rig.health) h.status = HealthStatus::kDead;
  rig.tick();
  EXPECT_EQ(rig.out.health_reaction, HealthReaction::kSlow);
  EXPECT_EQ(rig.out.health_rule, 1);
}

TEST(Health, ASensorThatNeverReportedIsDead) {
  Rig rig = with_rules({{"gnss", HealthReaction::kWarn}});
  rig.health.clear();
  rig.tick();
  EXPECT_EQ(rig.out.health_reaction, HealthReaction::kWarn);
}

TEST(Health, LastReportIsKeptBetweenSteps) {
  Rig rig = with_rules({{"gnss", HealthReaction::kWarn}});
  rig.tick();
  rig.health.clear();  // no news this step: still ok
  rig.tick();
  EXPECT_EQ(rig.out.health_reaction, HealthReaction::kIgnore);
}

TEST(Health, SlowCapsTheSpeed) {
  Rig rig = with_rules({{"gnss", HealthReaction::kSlow}});
  rig.report.speed_mps = rig.config.limits.slow_speed_mps + 1.0;
  rig.hold_accel = 1.0;
  rig.to_engaged();
  for (int i = 0; i < 5; ++i) rig.tick(rig.current());
  EXPECT_GT(rig.out.actuation.accel_mps2, 0.0);
  rig.health[0].status = HealthStatus::kStale;
  for (int i = 0; i < 200; ++i) rig.tick(rig.current());
  EXPECT_DOUBLE_EQ(rig.out.actuation.accel_mps2, -rig.config.limits.overspeed_decel_mps2);
  EXPECT_EQ(rig.mode(), Mode::kEngaged);
  EXPECT_EQ(rig.out.clamps[0].bound, Bound::kSpeedCap);
}

TEST(Health, SafeStopReactionStopsTheCar) {
  Rig rig = with_rules({{"lidar", HealthReaction::kSafeStop}});
  rig.to_engaged();
  rig.health[0].status = HealthStatus::kDead;
  rig.tick(rig.current());
  EXPECT_EQ(rig.mode(), Mode::kSafeStop);
  EXPECT_EQ(rig.out.transition->event, Event::kHealthSafeStop);
}

TEST(Health, UnlistedSensorsAreIgnored) {
  Rig rig;
  rig.health = {health_of("gnss", HealthStatus::kDead)};
  rig.to_engaged();
  EXPECT_EQ(rig.mode(), Mode::kEngaged);
  EXPECT_EQ(rig.out.health_reaction, HealthReaction::kIgnore);
}

}  // namespace
}  // namespace zeus::safety::test
