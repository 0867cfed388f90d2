// Commands are per lease: only a command sent under the lease in force counts as fresh, for
// engaging and for actuating in ENGAGED.
#include <gtest/gtest.h>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

// Client B arms and engages 10 ms after client A disarmed, never sending a command: A's last
// command (steer 0.5, accel 2) must not be actuated under B's lease.
TEST(Lease, EngagingNeedsACommandOfOnesOwn) {
  Rig rig;
  rig.lease = 1;  // A
  rig.to_armed();
  rig.tick(rig.command(0.5, 2.0));
  rig.tick(rig.command(0.5, 2.0), {Request::kDisarm});
  ASSERT_EQ(rig.mode(), Mode::kStandby);
  rig.lease = 2;  // B takes the lease and never commands
  rig.tick(std::nullopt, {Request::kArm});
  ASSERT_EQ(rig.mode(), Mode::kArmed);
  rig.tick(std::nullopt, {Request::kEngage});
  EXPECT_FALSE(rig.reply().accepted);
  EXPECT_EQ(rig.reply().reason, Refusal::kNoFreshCommand);
  EXPECT_EQ(rig.mode(), Mode::kArmed);
  EXPECT_FALSE(rig.out.command_fresh);
  EXPECT_FALSE(rig.out.actuation.enable);
  // With a command of its own, B engages.
  rig.tick(rig.command(0.0, 0.0), {Request::kEngage});
  EXPECT_TRUE(rig.reply().accepted);
  EXPECT_EQ(rig.mode(), Mode::kEngaged);
}

TEST(Lease, ALeaseChangeWhileEngagedStopsAtOnce) {
  Rig rig;
  rig.lease = 1;
  rig.hold_steer = 0.2;
  rig.to_engaged();
  rig.tick(rig.current());
  ASSERT_EQ(rig.mode(), Mode::kEngaged);
  rig.lease = 2;  // the old command is not the new lease's
  rig.tick();
  EXPECT_EQ(rig.mode(), Mode::kSafeStop);
  ASSERT_TRUE(rig.out.transition.has_value());
  EXPECT_EQ(rig.out.transition->event, Event::kCommandTimeout);
  EXPECT_FALSE(rig.out.command_fresh);
}

TEST(Lease, ACommandUnderAnotherLeaseIsNotFresh) {
  Rig rig;
  rig.lease = 3;
  rig.to_armed();
  Command stale = rig.command(0.0, 0.0);
  stale.lease = 2;  // authorised under an earlier lease, delivered late
  rig.tick(stale, {Request::kEngage});
  EXPECT_EQ(rig.reply().reason, Refusal::kNoFreshCommand);
}

}  // namespace
}  // namespace zeus::safety::test
