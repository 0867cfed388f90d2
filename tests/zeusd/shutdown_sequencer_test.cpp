#include "zeus/daemon/shutdown_sequencer.hpp"

#include <gtest/gtest.h>

namespace zeus::daemon {
namespace {

using safety::Mode;
using safety::Request;
constexpr std::int64_t kTimeout = 15'000'000'000;

TEST(ShutdownSequencer, RunsUntilASignal) {
  ShutdownSequencer s(kTimeout);
  EXPECT_FALSE(s.may_exit(Mode::kStandby, 0));
  EXPECT_FALSE(s.stopping());
}

TEST(ShutdownSequencer, StandbyExitsAtOnceWithoutARequest) {
  ShutdownSequencer s(kTimeout);
  EXPECT_EQ(s.begin(Mode::kStandby, 0), std::nullopt);
  EXPECT_TRUE(s.may_exit(Mode::kStandby, 0));
  EXPECT_FALSE(s.timed_out());
}

TEST(ShutdownSequencer, EngagedDisengagesAndWaitsForTheSafeStopToFinish) {
  ShutdownSequencer s(kTimeout);
  EXPECT_EQ(s.begin(Mode::kEngaged, 100), Request::kDisengage);
  EXPECT_EQ(s.begin(Mode::kEngaged, 200), std::nullopt);  // a second SIGTERM adds nothing
  EXPECT_FALSE(s.may_exit(Mode::kEngaged, 1000));         // the request is handled next step
  EXPECT_FALSE(s.may_exit(Mode::kSafeStop, 5'000'000'000));
  EXPECT_TRUE(s.may_exit(Mode::kStandby, 6'000'000'000));
  EXPECT_FALSE(s.timed_out());
}

TEST(ShutdownSequencer, ArmedDisarms) {
  ShutdownSequencer s(kTimeout);
  EXPECT_EQ(s.begin(Mode::kArmed, 0), Request::kDisarm);
  EXPECT_FALSE(s.may_exit(Mode::kArmed, 1));
  EXPECT_TRUE(s.may_exit(Mode::kStandby, 2));
}

TEST(ShutdownSequencer, GivesUpExactlyAtTheTimeout) {
  ShutdownSequencer s(kTimeout);
  s.begin(Mode::kSafeStop, 1000);
  EXPECT_FALSE(s.may_exit(Mode::kSafeStop, 1000 + kTimeout - 1));
  EXPECT_TRUE(s.may_exit(Mode::kSafeStop, 1000 + kTimeout));
  EXPECT_TRUE(s.timed_out());
}

TEST(ShutdownSequencer, FaultExitsAtOnce) {
  ShutdownSequencer s(kTimeout);
  s.begin(Mode::kEngaged, 0);
  EXPECT_TRUE(s.may_exit(Mode::kFault, 1));
}

TEST(ShutdownSequencer, OnlyStopRequestsPassWhileStopping) {
  EXPECT_FALSE(ShutdownSequencer::allowed_while_stopping(Request::kArm));
  EXPECT_FALSE(ShutdownSequencer::allowed_while_stopping(Request::kEngage));
  EXPECT_FALSE(ShutdownSequencer::allowed_while_stopping(Request::kReset));
  EXPECT_TRUE(ShutdownSequencer::allowed_while_stopping(Request::kDisengage));
  EXPECT_TRUE(ShutdownSequencer::allowed_while_stopping(Request::kEstop));
  EXPECT_TRUE(ShutdownSequencer::allowed_while_stopping(Request::kDisarm));
}

}  // namespace
}  // namespace zeus::daemon
