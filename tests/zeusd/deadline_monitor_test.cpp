#include "zeus/daemon/deadline_monitor.hpp"

#include <gtest/gtest.h>

namespace zeus::daemon {
namespace {

constexpr std::int64_t kPeriod = 10'000'000;

TickTiming tick(std::int64_t deadline, std::int64_t wake_late, std::int64_t work,
                std::uint64_t expirations = 1) {
  return {deadline, deadline + wake_late, deadline + wake_late + work, expirations};
}

TEST(DeadlineMonitor, OnTimeTickIsNotAnOverrun) {
  DeadlineMonitor m(kPeriod);
  EXPECT_FALSE(m.record(tick(kPeriod, 50'000, 200'000)));
  EXPECT_EQ(m.stats().ticks, 1u);
  EXPECT_EQ(m.stats().overruns, 0u);
  EXPECT_EQ(m.stats().last_wake_latency_ns, 50'000);
  EXPECT_EQ(m.stats().last_work_ns, 200'000);
}

TEST(DeadlineMonitor, FinishingExactlyAtNextDeadlineIsOnTimeOneNanosecondLaterIsNot) {
  DeadlineMonitor m(kPeriod);
  EXPECT_FALSE(m.record(tick(kPeriod, 0, kPeriod)));
  EXPECT_TRUE(m.record(tick(2 * kPeriod, 0, kPeriod + 1)));
  EXPECT_EQ(m.stats().overruns, 1u);
}

TEST(DeadlineMonitor, SkippedExpirationsCountAsMissedTicks) {
  DeadlineMonitor m(kPeriod);
  EXPECT_TRUE(m.record(tick(kPeriod, 0, 1000, 3)));
  EXPECT_EQ(m.stats().missed_ticks, 2u);
  EXPECT_EQ(m.stats().overrun_streak, 1u);
}

TEST(DeadlineMonitor, StreakResetsAfterAGoodTick) {
  DeadlineMonitor m(kPeriod);
  for (int i = 1; i <= 4; ++i) m.record(tick(i * kPeriod, 0, 2 * kPeriod));
  EXPECT_EQ(m.stats().overrun_streak, 4u);
  m.record(tick(5 * kPeriod, 0, 1000));
  EXPECT_EQ(m.stats().overrun_streak, 0u);
  EXPECT_EQ(m.stats().overruns, 4u);
  EXPECT_EQ(m.stats().max_work_ns, 2 * kPeriod);
}

// p50/p99/max of step lateness: 10 us bins, the quantile is its bin's upper edge, never above
// the maximum; a skipped tick counts a period late; early wakes count as on time.
TEST(DeadlineMonitor, LatenessQuantilesFromTheWakeLatency) {
  DeadlineMonitor m(kPeriod);
  EXPECT_EQ(m.stats().lateness.quantile_ns(0.99), 0);
  for (int i = 1; i <= 98; ++i) m.record(tick(i * kPeriod, 15'000, 1000));  // 15 us late
  m.record(tick(99 * kPeriod, 400'000, 1000));                              // 0.4 ms
  m.record(tick(100 * kPeriod, 3'000'000, 1000));                           // 3 ms
  const auto& late = m.stats().lateness;
  EXPECT_EQ(late.count(), 100u);
  EXPECT_EQ(late.quantile_ns(0.5), 20'000);
  EXPECT_EQ(late.quantile_ns(0.98), 20'000);
  EXPECT_EQ(late.quantile_ns(0.99), 410'000);
  EXPECT_EQ(late.quantile_ns(1.0), 3'000'000);
  EXPECT_EQ(late.max_ns(), 3'000'000);
  m.record(tick(101 * kPeriod, -5000, 1000));
  m.record(tick(103 * kPeriod, 0, 1000, 3));  // two ticks skipped
  EXPECT_EQ(late.max_ns(), 2 * kPeriod);
  // Beyond the histogram's 20 ms: the last bin, the exact maximum beside it.
  m.record(tick(104 * kPeriod, 0, 1000, 5));
  EXPECT_EQ(late.quantile_ns(1.0), 4 * kPeriod);
}

// Two threads' histograms as one: counts add, the maximum is the larger one.
TEST(DeadlineMonitor, LatenessHistogramsAdd) {
  LatenessHistogram a, b;
  for (int i = 0; i < 99; ++i) a.record(15'000);
  b.record(7'000'000);
  a.add(b);
  EXPECT_EQ(a.count(), 100u);
  EXPECT_EQ(a.quantile_ns(0.99), 20'000);
  EXPECT_EQ(a.quantile_ns(1.0), 7'000'000);
  EXPECT_EQ(a.max_ns(), 7'000'000);
}

TEST(WatchdogGate, HealthyOnlyWhenTickingRecentlyWithoutLongOverrunStreak) {
  WatchdogGate gate{kPeriod, 3, 3};
  DeadlineMonitor m(kPeriod);
  EXPECT_FALSE(gate.healthy(m.stats(), 0));  // never ticked
  m.record(tick(kPeriod, 0, 1000));
  const std::int64_t finished = kPeriod + 1000;
  EXPECT_TRUE(gate.healthy(m.stats(), finished + 3 * kPeriod));
  EXPECT_FALSE(gate.healthy(m.stats(), finished + 3 * kPeriod + 1));  // loop went silent
  for (int i = 2; i <= 4; ++i) m.record(tick(i * kPeriod, 0, 2 * kPeriod));
  EXPECT_FALSE(gate.healthy(m.stats(), m.stats().last_finished_ns));  // streak of 3
}

}  // namespace
}  // namespace zeus::daemon
