#include "zeus/daemon/request_inbox.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "zeus/safety/transitions.hpp"

namespace zeus::daemon {
namespace {

using safety::Request;

LocalStopRequest local(std::uint64_t connection) {
  LocalStopRequest r;
  r.connection = connection;
  return r;
}

std::vector<Request> kinds(const std::vector<PendingRequest>& taken) {
  std::vector<Request> out;
  for (const auto& t : taken) out.push_back(t.request);
  return out;
}

TEST(RequestInbox, ZeusdsOwnStopsComeFirstThenTheLocalSocketsInArrivalOrder) {
  StepLog log;
  RequestInbox inbox(nullptr, nullptr, log);
  inbox.add_local(Request::kReset, local(1));
  inbox.add_local(Request::kEstop, local(2));
  inbox.inject(Request::kDisengage, "shutdown");
  const auto taken = inbox.take();
  EXPECT_EQ(kinds(taken), (std::vector{Request::kDisengage, Request::kReset, Request::kEstop}));
  EXPECT_EQ(taken[0].why, "shutdown");
  EXPECT_FALSE(taken[0].from_local);
  ASSERT_TRUE(taken[1].from_local);
  EXPECT_EQ(taken[1].from_local->connection, 1u);
  EXPECT_EQ(taken[2].from_local->connection, 2u);
  EXPECT_TRUE(inbox.take().empty());
}

TEST(RequestInbox, EachOwnStopWaitsOnceAndAtMostFourAtATime) {
  StepLog log;
  RequestInbox inbox(nullptr, nullptr, log);
  inbox.inject(Request::kDisengage, "shutdown");
  inbox.inject(Request::kDisengage, "commander lost");  // the same stop: already waiting
  EXPECT_EQ(inbox.take().size(), 1u);
  for (const Request r : {Request::kArm, Request::kDisarm, Request::kEngage, Request::kDisengage,
                          Request::kReset, Request::kEstop}) {
    inbox.inject(r, "test");
  }
  EXPECT_EQ(inbox.take().size(), RequestInbox::kMaxInjected);
}

TEST(RequestInbox, AStepTakesAtMostWhatTheCoreTakesTheRestWaitForTheNext) {
  StepLog log;
  RequestInbox inbox(nullptr, nullptr, log);
  inbox.inject(Request::kEstop, "shutdown");
  for (std::uint64_t i = 0; i < safety::kMaxRequestsPerStep + 2; ++i) {
    inbox.add_local(Request::kDisengage, local(i));
  }
  const auto first = inbox.take();
  ASSERT_EQ(first.size(), safety::kMaxRequestsPerStep);
  EXPECT_EQ(first.front().request, Request::kEstop);
  EXPECT_EQ(first.back().from_local->connection, safety::kMaxRequestsPerStep - 2);
  const auto second = inbox.take();
  ASSERT_EQ(second.size(), 3u);
  EXPECT_EQ(second.front().from_local->connection, safety::kMaxRequestsPerStep - 1);
}

TEST(RequestInbox, EveryDecisionIsLoggedWithWhoAskedEscaped) {
  StepLog log;
  RequestInbox inbox(nullptr, nullptr, log);
  std::vector<PendingRequest> taken(2);
  taken[0].request = Request::kDisengage;
  taken[0].why = "shutdown";
  taken[1].request = Request::kEngage;
  taken[1].from_client = link::IncomingRequest{"guid", "evil\nFORGED line", 7, Request::kEngage, 0};
  safety::Outputs outputs;
  outputs.replies.push_back(
      {Request::kDisengage, true, safety::Refusal::kNone, safety::Mode::kSafeStop});
  outputs.replies.push_back(
      {Request::kEngage, false, safety::Refusal::kNotAllowedInMode, safety::Mode::kSafeStop});
  inbox.answer(taken, outputs);
  const auto said = log.take();
  ASSERT_EQ(said.lines.size(), 2u);
  EXPECT_EQ(said.lines[0].level, LogLevel::kInfo);
  EXPECT_EQ(said.lines[0].text,
            "request_accepted request=disengage from=\"shutdown\" mode=SAFE_STOP");
  EXPECT_EQ(said.lines[1].level, LogLevel::kWarn);
  EXPECT_EQ(said.lines[1].text, std::string("request_refused request=engage from=\"evil\\nFORGED "
                                            "line\" reason=\"") +
                                    safety::to_string(safety::Refusal::kNotAllowedInMode) +
                                    "\" mode=SAFE_STOP");
}

}  // namespace
}  // namespace zeus::daemon
