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
