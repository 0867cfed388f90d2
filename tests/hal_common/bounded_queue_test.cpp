#include "zeus/hal/bounded_queue.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <thread>

namespace zeus::hal {
namespace {

using namespace std::chrono_literals;

TEST(BoundedQueue, KeepsOrderAndDropsTheOldestWhenFull) {
  BoundedQueue<int> queue(3);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(queue.push(i), 0u);
  EXPECT_EQ(queue.push(3), 1u);
  EXPECT_EQ(queue.push(4), 1u);
  EXPECT_EQ(queue.drops(), 2u);
  EXPECT_EQ(queue.size(), 3u);
  EXPECT_EQ(queue.pop(), 2);
  EXPECT_EQ(queue.pop(), 3);
  EXPECT_EQ(queue.pop(), 4);
  EXPECT_EQ(queue.pop(), std::nullopt);
}

TEST(BoundedQueue, ZeroCapacityStillHoldsTheNewestItem) {
  BoundedQueue<int> queue(0);
  EXPECT_EQ(queue.capacity(), 1u);
  queue.push(1);
  queue.push(2);
  EXPECT_EQ(queue.pop(), 2);
  EXPECT_EQ(queue.drops(), 1u);
}

TEST(BoundedQueue, PopWaitsForAProducer) {
  BoundedQueue<std::unique_ptr<int>> queue(2);
  std::thread producer([&] {
    std::this_thread::sleep_for(20ms);
    queue.push(std::make_unique<int>(7));
  });
  const auto item = queue.pop(5s);
  producer.join();
  ASSERT_TRUE(item.has_value());
  EXPECT_EQ(**item, 7);
}

TEST(BoundedQueue, PopTimesOutEmpty) {
  BoundedQueue<int> queue(2);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(queue.pop(30ms), std::nullopt);
  EXPECT_GE(std::chrono::steady_clock::now() - start, 30ms);
}

TEST(BoundedQueue, FinishWakesAWaitingConsumerAndKeepsQueuedItems) {
  BoundedQueue<int> queue(4);
  queue.push(1);
  queue.finish();
  EXPECT_TRUE(queue.finished());
  EXPECT_EQ(queue.pop(5s), 1);
  std::thread finisher([&] {
    std::this_thread::sleep_for(20ms);
    queue.finish();
  });
  queue.restart();
  EXPECT_FALSE(queue.finished());
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(queue.pop(10s), std::nullopt);  // woken by finish(), not the timeout
  finisher.join();
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
}

}  // namespace
}  // namespace zeus::hal
