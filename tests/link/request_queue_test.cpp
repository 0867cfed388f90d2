// RequestQueue (pure): per-sender bounds, stops first, per-sender reply caches (with one shared
// queue, a flood of disarm requests delayed an e-stop by 19.6 s and evicted its cached reply).
#include "zeus/link/request_queue.hpp"

#include <gtest/gtest.h>

#include <string>

namespace zeus::link {
namespace {

IncomingRequest req(const std::string& sender, std::uint64_t id, safety::Request type,
                    std::int64_t now = 0) {
  return IncomingRequest{sender, "name", id, type, now};
}

TEST(RequestQueue, AFloodFromOneSenderIsBoundedAndNeverDelaysAnotherSendersEstop) {
  RequestQueue q;
  int accepted = 0;
  for (std::uint64_t id = 1; id <= 10'000; ++id) {
    accepted += q.offer(req("flooder", id, safety::Request::kDisarm)) ? 1 : 0;
  }
  EXPECT_EQ(accepted, 4);  // pending_per_sender
  EXPECT_EQ(q.dropped(), 10'000u - 4);
  EXPECT_TRUE(q.offer(req("operator", 1, safety::Request::kEstop)));
  const auto batch = q.take(8);
  ASSERT_FALSE(batch.empty());
  EXPECT_EQ(batch.front().client_id, "operator");  // the estop first, not behind 4 disarms
  EXPECT_EQ(batch.front().request, safety::Request::kEstop);
  EXPECT_EQ(batch.size(), 5u);
  EXPECT_EQ(q.pending(), 0u);
}

TEST(RequestQueue, NewRequestsAreRateLimitedPerSender) {
  RequestQueue q;  // 50 per second, bursts of 16
  int admitted = 0;
  for (int i = 0; i < 1000; ++i) admitted += q.admit("flooder", 1'000'000'000 + i * 100'000);
  // 0.1 s of a 10 k/s flood: the burst plus 50/s for 0.1 s.
  EXPECT_GE(admitted, 16);
  EXPECT_LE(admitted, 22);
  EXPECT_TRUE(q.admit("operator", 1'000'000'000 + 100'000'000));  // its own budget
  EXPECT_GE(q.dropped(), 1000u - 22);
  // A second later the flooder has its budget back, not more.
  int later = 0;
  for (int i = 0; i < 100; ++i) later += q.admit("flooder", 3'000'000'000);
  EXPECT_EQ(later, 16);
}

TEST(RequestQueue, StopsComeBeforeOtherRequestsStrongestFirst) {
  RequestQueue q;
  ASSERT_TRUE(q.offer(req("a", 1, safety::Request::kArm)));
  ASSERT_TRUE(q.offer(req("b", 1, safety::Request::kDisarm)));
  ASSERT_TRUE(q.offer(req("c", 1, safety::Request::kDisengage)));
  ASSERT_TRUE(q.offer(req("d", 1, safety::Request::kEngage)));
  ASSERT_TRUE(q.offer(req("e", 1, safety::Request::kEstop)));
  EXPECT_TRUE(q.stop_pending());
  const auto batch = q.take(8);
  ASSERT_EQ(batch.size(), 5u);
  EXPECT_EQ(batch[0].request, safety::Request::kEstop);
  EXPECT_EQ(batch[1].request, safety::Request::kDisengage);
  EXPECT_EQ(batch[2].request, safety::Request::kDisarm);
  EXPECT_FALSE(is_stop(batch[3].request));
  EXPECT_FALSE(is_stop(batch[4].request));
  EXPECT_FALSE(q.stop_pending());
}

TEST(RequestQueue, ASendersOwnStopOvertakesItsEarlierArm) {
  RequestQueue q;
  ASSERT_TRUE(q.offer(req("a", 1, safety::Request::kArm)));
  ASSERT_TRUE(q.offer(req("a", 2, safety::Request::kEstop)));
  const auto batch = q.take(8);
  ASSERT_EQ(batch.size(), 2u);
  EXPECT_EQ(batch[0].request_id, 2u);
  EXPECT_EQ(batch[1].request_id, 1u);
}

TEST(RequestQueue, TakeIsBoundedAndRoundRobinOverSenders) {
  RequestQueue q;
  for (const char* s : {"a", "b", "c"}) {
    for (std::uint64_t id = 1; id <= 4; ++id)
      ASSERT_TRUE(q.offer(req(s, id, safety::Request::kArm)));
  }
  const auto first = q.take(3);
  ASSERT_EQ(first.size(), 3u);
  EXPECT_EQ(first[0].client_id, "a");
  EXPECT_EQ(first[1].client_id, "b");
  EXPECT_EQ(first[2].client_id, "c");
  // The next take starts with the next sender; each sender's own order is kept.
  const auto second = q.take(3);
  ASSERT_EQ(second.size(), 3u);
  EXPECT_EQ(second[0].client_id, "b");
  EXPECT_EQ(second[0].request_id, 2u);
  EXPECT_EQ(q.pending(), 6u);
}

TEST(RequestQueue, ResendsAreRecognisedWhilePendingAndAnsweredFromTheCache) {
  RequestQueue q;
  EXPECT_EQ(q.lookup("a", 7, 0).seen, RequestQueue::Seen::kNew);
  ASSERT_TRUE(q.offer(req("a", 7, safety::Request::kEstop)));
  EXPECT_EQ(q.lookup("a", 7, 0).seen, RequestQueue::Seen::kPending);
  q.take(8);
  q.remember("a", 7, Answer{6, true, "", safety::Mode::kSafeStop}, 0);
  const auto again = q.lookup("a", 7, 0);
  ASSERT_EQ(again.seen, RequestQueue::Seen::kAnswered);
  ASSERT_TRUE(again.answer);
  EXPECT_TRUE(again.answer->accepted);
  EXPECT_EQ(again.answer->mode, safety::Mode::kSafeStop);
}

TEST(RequestQueue, AFloodOfAnswersEvictsOnlyTheFloodersOwn) {
  RequestQueue q;
  q.remember("operator", 1, Answer{6, true, "", safety::Mode::kSafeStop}, 0);
  for (std::uint64_t id = 1; id <= 100'000; ++id) {
    q.remember("flooder", id, Answer{2, false, "not allowed", safety::Mode::kEngaged}, 0);
  }
  EXPECT_EQ(q.lookup("operator", 1, 0).seen, RequestQueue::Seen::kAnswered);
  EXPECT_EQ(q.lookup("flooder", 100'000, 0).seen, RequestQueue::Seen::kAnswered);
  EXPECT_EQ(q.lookup("flooder", 1, 0).seen, RequestQueue::Seen::kNew);  // its own, evicted
}

TEST(RequestQueue, ManySendersEvictTheLongestSilentWithNothingWaiting) {
  RequestQueue q(RequestQueue::Limits{4, 32, 3});
  q.remember("old", 1, Answer{}, 10);
  ASSERT_TRUE(q.offer(req("busy", 1, safety::Request::kArm, 5)));  // waiting: never evicted
  q.remember("recent", 1, Answer{}, 30);
  q.remember("new", 1, Answer{}, 40);
  EXPECT_EQ(q.senders(), 3u);
  EXPECT_EQ(q.lookup("old", 1, 40).seen, RequestQueue::Seen::kNew);
  EXPECT_EQ(q.lookup("busy", 1, 40).seen, RequestQueue::Seen::kPending);
  EXPECT_EQ(q.lookup("recent", 1, 40).seen, RequestQueue::Seen::kAnswered);
  // Every slot waiting: a further sender's request is dropped, not anyone's queue.
  ASSERT_TRUE(q.offer(req("recent", 2, safety::Request::kArm, 41)));
  ASSERT_TRUE(q.offer(req("new", 2, safety::Request::kArm, 41)));
  EXPECT_FALSE(q.offer(req("stranger", 1, safety::Request::kEstop, 42)));
  EXPECT_EQ(q.pending(), 3u);
}

}  // namespace
}  // namespace zeus::link
