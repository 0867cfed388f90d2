// Command authority rules, with a fake clock (pure: no DDS, no threads).
#include <gtest/gtest.h>

#include <limits>

#include "zeus/link/command_authority.hpp"

namespace zeus::link {
namespace {

constexpr std::int64_t kMs = 1'000'000;

class AuthorityTest : public ::testing::Test {
 protected:
  Instant at(std::int64_t ms) const { return Instant{ms * kMs, kWallBase + ms * kMs}; }
  std::int64_t wall(std::int64_t ms) const { return kWallBase + ms * kMs; }
  // arm as `who` at time ms, with the safety core accepting.
  void grant(const std::string& who, std::int64_t ms) {
    ASSERT_TRUE(authority.check_request(at(ms), who, who + "-name", RequestType::kArm).allowed);
    authority.finish_request(at(ms), who, who + "-name", RequestType::kArm, true);
    ASSERT_TRUE(authority.lease());
    ASSERT_EQ(authority.lease()->holder, who);
  }

  static constexpr std::int64_t kWallBase = 1'700'000'000'000'000'000;
  CommandAuthority authority{AuthorityConfig{100 * kMs, 20 * kMs, 500 * kMs}};
};

TEST_F(AuthorityTest, CommandsWithoutLeaseAreRejected) {
  const auto v = authority.on_command(at(0), "a", 1, wall(0));
  EXPECT_EQ(v.rejection, Rejection::kNotCommander);
  EXPECT_NE(v.detail.find("nobody holds the lease"), std::string::npos) << v.detail;
  EXPECT_EQ(authority.counters().not_commander, 1u);
  EXPECT_EQ(authority.last_rejection(), v.detail);
}

TEST_F(AuthorityTest, ArmGrantsLeaseAndCommandsAreAccepted) {
  grant("a", 0);
  EXPECT_FALSE(authority.lease()->provisional);
  EXPECT_TRUE(authority.on_command(at(10), "a", 1, wall(9)).accepted());
  EXPECT_TRUE(authority.on_command(at(20), "a", 2, wall(19)).accepted());
  EXPECT_EQ(authority.counters().accepted, 2u);
  EXPECT_EQ(authority.lease()->last_command_mono_ns, 20 * kMs);
}

TEST_F(AuthorityTest, SecondCommanderIsRejectedAndReported) {
  grant("a", 0);
  const auto arm_b = authority.check_request(at(5), "b", "b-name", RequestType::kArm);
  EXPECT_FALSE(arm_b.allowed);
  EXPECT_NE(arm_b.reason.find("a-name"), std::string::npos) << arm_b.reason;
  const auto engage_b = authority.check_request(at(5), "b", "b-name", RequestType::kEngage);
  EXPECT_FALSE(engage_b.allowed);
  const auto cmd_b = authority.on_command(at(6), "b", 1, wall(6));
  EXPECT_EQ(cmd_b.rejection, Rejection::kNotCommander);
  EXPECT_EQ(authority.counters().not_commander, 3u);
  EXPECT_EQ(authority.lease()->holder, "a");
}

TEST_F(AuthorityTest, AnyoneMayStopTheCar) {
  grant("a", 0);
  for (auto type : {RequestType::kDisengage, RequestType::kEstop, RequestType::kDisarm}) {
    EXPECT_TRUE(authority.check_request(at(1), "operator", "zeusctl", type).allowed);
  }
  // ... but disarm by someone else does not hand them, or drop, the lease.
  authority.finish_request(at(2), "operator", "zeusctl", RequestType::kDisarm, true);
  EXPECT_EQ(authority.lease()->holder, "a");
  EXPECT_FALSE(authority.check_request(at(3), "operator", "zeusctl", RequestType::kReset).allowed);
}

TEST_F(AuthorityTest, SafetyRefusalDropsTheReservation) {
  const auto v = authority.check_request(at(0), "a", "a-name", RequestType::kArm);
  ASSERT_TRUE(v.allowed);
  EXPECT_TRUE(v.acquires_lease);
  ASSERT_TRUE(authority.lease());
  EXPECT_TRUE(authority.lease()->provisional);
  // While reserved, a second client cannot sneak in.
  EXPECT_FALSE(authority.check_request(at(1), "b", "b-name", RequestType::kArm).allowed);
  EXPECT_FALSE(authority.finish_request(at(2), "a", "a-name", RequestType::kArm, false));
  EXPECT_FALSE(authority.lease());
  EXPECT_TRUE(authority.check_request(at(3), "b", "b-name", RequestType::kArm).allowed);
}

TEST_F(AuthorityTest, DisarmByHolderReleasesLease) {
  grant("a", 0);
  const auto loss = authority.finish_request(at(1), "a", "a-name", RequestType::kDisarm, true);
  ASSERT_TRUE(loss);
  EXPECT_EQ(loss->why, LeaseEnd::kReleased);
  EXPECT_FALSE(authority.lease());
  grant("b", 2);
}

TEST_F(AuthorityTest, SequenceMustIncrease) {
  grant("a", 0);
  ASSERT_TRUE(authority.on_command(at(1), "a", 5, wall(1)).accepted());
  EXPECT_EQ(authority.on_command(at(2), "a", 5, wall(2)).rejection, Rejection::kReplayed);
  EXPECT_EQ(authority.on_command(at(3), "a", 4, wall(3)).rejection, Rejection::kReplayed);
  EXPECT_TRUE(authority.on_command(at(4), "a", 9, wall(4)).accepted());
  EXPECT_EQ(authority.counters().replayed, 2u);
}

// A history kept across leases would lock out for good a participant that once sent UINT64_MAX
// (nothing is above it). The history is the lease's: within it the numbers must rise, a new lease
// starts afresh.
TEST_F(AuthorityTest, SequenceHistoryIsPerLease) {
  grant("a", 0);
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  ASSERT_TRUE(authority.on_command(at(1), "a", max, wall(1)).accepted());
  EXPECT_EQ(authority.on_command(at(2), "a", 1, wall(2)).rejection, Rejection::kReplayed);
  authority.finish_request(at(3), "a", "a-name", RequestType::kDisarm, true);
  grant("a", 4);
  EXPECT_TRUE(authority.on_command(at(5), "a", 1, wall(5)).accepted());
  EXPECT_EQ(authority.on_command(at(6), "a", 1, wall(6)).rejection, Rejection::kReplayed);
}

// Every lease acquired gets the next generation; the commands accepted under it carry it.
TEST_F(AuthorityTest, CommandsCarryTheGenerationOfTheirLease) {
  EXPECT_EQ(authority.lease_in_force(), 0u);
  grant("a", 0);
  const std::uint64_t first = authority.lease_in_force();
  EXPECT_GT(first, 0u);
  EXPECT_EQ(authority.on_command(at(1), "a", 1, wall(1)).lease, first);
  authority.finish_request(at(2), "a", "a-name", RequestType::kDisarm, true);
  EXPECT_EQ(authority.lease_in_force(), 0u);
  // A reservation is already the new generation (the core judges the engage under it).
  ASSERT_TRUE(authority.check_request(at(3), "b", "b-name", RequestType::kArm).allowed);
  const std::uint64_t second = authority.lease_in_force();
  EXPECT_GT(second, first);
  authority.finish_request(at(3), "b", "b-name", RequestType::kArm, true);
  EXPECT_EQ(authority.on_command(at(4), "b", 1, wall(4)).lease, second);
  EXPECT_EQ(authority.on_command(at(5), "a", 2, wall(5)).lease, 0u);  // rejected: no lease
  // Another client re-arming after a refusal is yet another generation.
  authority.on_liveliness_lost("b");
  grant("a", 6);
  EXPECT_GT(authority.lease_in_force(), second);
}

// With nobody holding the lease, a reset out of FAULT must still not be anyone's to make.
TEST_F(AuthorityTest, ResetNeedsTheLease) {
  const auto stranger = authority.check_request(at(0), "x", "x-name", RequestType::kReset);
  EXPECT_FALSE(stranger.allowed);
  EXPECT_NE(stranger.reason.find("reset needs the commander's lease"), std::string::npos)
      << stranger.reason;
  EXPECT_NE(stranger.reason.find("--local"), std::string::npos) << stranger.reason;
  EXPECT_FALSE(authority.lease());  // and it reserved nothing
  EXPECT_EQ(authority.counters().not_commander, 1u);
  grant("a", 1);
  EXPECT_TRUE(authority.check_request(at(2), "a", "a-name", RequestType::kReset).allowed);
  EXPECT_FALSE(authority.check_request(at(3), "x", "x-name", RequestType::kReset).allowed);
}

TEST_F(AuthorityTest, StaleAndFutureStampsAreRejected) {
  grant("a", 0);
  // Exactly at the limit is still fresh; one nanosecond more is stale.
  EXPECT_TRUE(authority.on_command(at(200), "a", 1, wall(100)).accepted());
  const auto stale = authority.on_command(Instant{300 * kMs, wall(300)}, "a", 2, wall(200) - 1);
  EXPECT_EQ(stale.rejection, Rejection::kStale);
  EXPECT_NE(stale.detail.find("100.0 ms old"), std::string::npos) << stale.detail;
  EXPECT_EQ(authority.on_command(at(400), "a", 3, wall(421)).rejection, Rejection::kFuture);
  EXPECT_TRUE(authority.on_command(at(500), "a", 4, wall(520)).accepted());
  EXPECT_EQ(authority.counters().stale, 1u);
  EXPECT_EQ(authority.counters().future, 1u);
  EXPECT_EQ(authority.counters().rejected(), 2u);
}

TEST_F(AuthorityTest, RejectedCommandDoesNotConsumeSequence) {
  grant("a", 0);
  EXPECT_EQ(authority.on_command(at(500), "a", 1, wall(0)).rejection, Rejection::kStale);
  EXPECT_TRUE(authority.on_command(at(501), "a", 1, wall(501)).accepted());
}

TEST_F(AuthorityTest, LivelinessLossDropsLeaseOnlyForHolder) {
  grant("a", 0);
  EXPECT_FALSE(authority.on_liveliness_lost("b"));
  const auto loss = authority.on_liveliness_lost("a");
  ASSERT_TRUE(loss);
  EXPECT_EQ(loss->why, LeaseEnd::kLivelinessLost);
  EXPECT_EQ(authority.counters().liveliness_lost, 1u);
  EXPECT_EQ(authority.on_command(at(1), "a", 1, wall(1)).rejection, Rejection::kNotCommander);
}

TEST_F(AuthorityTest, SilentLeaseTimesOutAndHeartbeatsKeepItAlive) {
  grant("a", 0);
  authority.on_heartbeat(at(400), "a");
  EXPECT_FALSE(authority.tick(at(900)));  // 500 ms since the heartbeat: still inside
  authority.on_heartbeat(at(900), "b");   // others' heartbeats do not count
  const auto loss = authority.tick(at(901));
  ASSERT_TRUE(loss);
  EXPECT_EQ(loss->why, LeaseEnd::kTimeout);
  EXPECT_EQ(authority.counters().lease_timeouts, 1u);
  EXPECT_FALSE(authority.lease());
}

TEST_F(AuthorityTest, CommandsRenewTheLease) {
  grant("a", 0);
  for (int ms = 100; ms <= 2000; ms += 100) {
    ASSERT_TRUE(
        authority.on_command(at(ms), "a", static_cast<std::uint64_t>(ms), wall(ms)).accepted());
    ASSERT_FALSE(authority.tick(at(ms + 50)));
  }
}

TEST_F(AuthorityTest, InvalidIsCounted) {
  authority.count_invalid("a", "steer_rad=nan: not finite");
  EXPECT_EQ(authority.counters().invalid, 1u);
  EXPECT_NE(authority.last_rejection().find("steer_rad=nan"), std::string::npos);
}

TEST_F(AuthorityTest, OthersCommandsDoNotTouchTheHoldersSequence) {
  grant("holder", 0);
  ASSERT_TRUE(authority.on_command(at(1), "holder", 10, wall(1)).accepted());
  for (int i = 0; i < 1000; ++i) {
    authority.on_command(at(2), "x" + std::to_string(i), 100, wall(2));
  }
  EXPECT_EQ(authority.on_command(at(3), "holder", 10, wall(3)).rejection, Rejection::kReplayed);
  EXPECT_TRUE(authority.on_command(at(4), "holder", 11, wall(4)).accepted());
}

}  // namespace
}  // namespace zeus::link
