#include "zeus/hal/clock.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace zeus::hal {
namespace {

std::int64_t ns_since_epoch(auto time_point) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(time_point.time_since_epoch())
      .count();
}

// Stamps from the helper and from std::chrono must be comparable: code that mixes a
// steady_clock deadline with a monotonic_ns() stamp relies on them reading the same clock.
TEST(Clock, MonotonicIsTheSteadyClock) {
  const std::int64_t before = ns_since_epoch(std::chrono::steady_clock::now());
  const std::int64_t ours = monotonic_ns();
  const std::int64_t after = ns_since_epoch(std::chrono::steady_clock::now());
  EXPECT_LE(before, ours);
  EXPECT_LE(ours, after);
}

TEST(Clock, RealtimeIsTheSystemClock) {
  const std::int64_t before = ns_since_epoch(std::chrono::system_clock::now());
  const std::int64_t ours = realtime_ns();
  const std::int64_t after = ns_since_epoch(std::chrono::system_clock::now());
  EXPECT_LE(before, ours);
  EXPECT_LE(ours, after);
  EXPECT_GT(ours, std::int64_t{1'600'000'000} * 1'000'000'000);  // a wall date, not an uptime
}

TEST(Clock, MonotonicNeverGoesBack) {
  std::int64_t last = monotonic_ns();
  for (int i = 0; i < 10000; ++i) {
    const std::int64_t now = monotonic_ns();
    ASSERT_GE(now, last);
    last = now;
  }
}

}  // namespace
}  // namespace zeus::hal
