#include "zeus/daemon/step_scheduler.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace zeus::daemon {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kPeriod = 10 * kMs;

// Runs the loop as zeusd does over [0, until_ns): commands arrive at `arrivals` (sorted), a step
// runs as soon as one is due (no wake-up latency). Returns the step times and, per command,
// how long it waited for the step that carried it.
struct LoopRun {
  std::vector<std::int64_t> steps;
  std::vector<std::int64_t> waits;
};
LoopRun simulate(bool on_command, const std::vector<std::int64_t>& arrivals,
                 std::int64_t until_ns) {
  StepScheduler s(kPeriod, on_command, 0);
  LoopRun run;
  std::size_t next = 0;
  std::vector<std::int64_t> waiting;  // arrival times not yet carried by a step
  while (true) {
    const std::int64_t arrival = next < arrivals.size() ? arrivals[next] : INT64_MAX;
    if (arrival < s.deadline_ns()) {  // the arrival comes first (ties: the step runs first)
      if (arrival >= until_ns) break;
      s.arrival(arrival);
      waiting.push_back(arrival);
      ++next;
      continue;
    }
    const std::int64_t now = s.deadline_ns();
    if (now >= until_ns) break;
    s.begin(now);
    run.steps.push_back(now);
    for (const auto a : waiting) run.waits.push_back(now - a);
    const bool carried = !waiting.empty();
    waiting.clear();
    s.end(carried);
  }
  return run;
}

std::vector<std::int64_t> every(std::int64_t first, std::int64_t period, int n,
                                std::int64_t jitter = 0) {
  std::vector<std::int64_t> v;
  for (int i = 0; i < n; ++i) v.push_back(first + i * period + ((i % 2) ? jitter : -jitter));
  return v;
}

std::int64_t max_of(const std::vector<std::int64_t>& v) {
  std::int64_t m = 0;
  for (const auto x : v) m = std::max(m, x);
  return m;
}
std::vector<std::int64_t> gaps(const std::vector<std::int64_t>& steps) {
  std::vector<std::int64_t> g;
  for (std::size_t i = 1; i < steps.size(); ++i) g.push_back(steps[i] - steps[i - 1]);
  return g;
}

TEST(StepScheduler, PeriodicStepsOnTheAbsoluteGridWhateverArrives) {
  const LoopRun run = simulate(false, every(3 * kMs, kPeriod, 50), 500 * kMs);
  ASSERT_EQ(run.steps.size(), 49u);
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    EXPECT_EQ(run.steps[i], static_cast<std::int64_t>(i + 1) * kPeriod);
  }
  EXPECT_EQ(max_of(run.waits), 7 * kMs);  // the tick quantisation on_command removes
}

TEST(StepScheduler, LateWakeReportsSkippedDeadlinesAndKeepsTheGrid) {
  StepScheduler s(kPeriod, false, 0);
  const ScheduledStep step = s.begin(kPeriod * 3 + 2 * kMs);  // woke 2.2 periods late
  EXPECT_EQ(step.expirations, 3u);
  EXPECT_EQ(step.deadline_ns, 3 * kPeriod);
  s.end(false);
  EXPECT_EQ(s.deadline_ns(), 4 * kPeriod);
}

TEST(StepScheduler, CommandsAtTheLoopRateLockTheLoopToThem) {
  // 100 Hz commands with +-1 ms jitter, arriving 3 ms after the loop's own phase.
  const LoopRun run = simulate(true, every(3 * kMs, kPeriod, 100, kMs), 1000 * kMs);
  ASSERT_EQ(run.waits.size(), 100u);
  for (std::size_t i = 0; i < run.waits.size(); ++i) EXPECT_EQ(run.waits[i], 0) << i;
  for (const auto g : gaps(run.steps)) {
    EXPECT_GE(g, kPeriod / 2);
    EXPECT_LE(g, kPeriod + kPeriod / 4);
  }
}

TEST(StepScheduler, SlowerCommandsStepAtOnceAndTheFallbackFillsIn) {
  const LoopRun run = simulate(true, every(4 * kMs, 2 * kPeriod, 40), 800 * kMs);  // 50 Hz
  EXPECT_EQ(max_of(run.waits), 0);
  // The bus still sees frames about every period on average, never further apart than 1.25.
  EXPECT_NEAR(static_cast<double>(run.steps.size()), 80.0, 3.0);
  for (const auto g : gaps(run.steps)) {
    EXPECT_GE(g, kPeriod / 2);
    EXPECT_LE(g, kPeriod + kPeriod / 4);
  }
}

// No two steps closer than half a period, also right after a fallback step (the safety core
// faults a command frame sooner than half its cycle): an irregular client waits at most that.
TEST(StepScheduler, IrregularSlowCommandsKeepTheGapAndWaitAtMostHalfAPeriod) {
  std::vector<std::int64_t> arrivals;  // ~33 Hz with the phase moving over the whole period
  for (std::int64_t t = 3 * kMs, i = 0; t < 2000 * kMs; ++i) {
    arrivals.push_back(t);
    t += 25 * kMs + (i * 7919 * 1000) % (10 * kMs);
  }
  const LoopRun run = simulate(true, arrivals, 2000 * kMs);
  ASSERT_GT(run.waits.size(), 50u);
  EXPECT_LE(max_of(run.waits), kPeriod / 2);
  for (const auto g : gaps(run.steps)) EXPECT_GE(g, kPeriod / 2);
}

TEST(StepScheduler, FasterCommandsAreCappedAtTwiceTheLoopRate) {
  const LoopRun run = simulate(true, every(1 * kMs, kPeriod / 4, 400), 1000 * kMs);  // 400 Hz
  for (const auto g : gaps(run.steps)) EXPECT_GE(g, kPeriod / 2);
  EXPECT_LE(run.steps.size(), 201u);
  EXPECT_LE(max_of(run.waits), kPeriod / 2);  // the newest command still goes out within 5 ms
}

TEST(StepScheduler, WithoutCommandsTheFallbackIsPeriodic) {
  StepScheduler s(kPeriod, true, 0);
  s.begin(kPeriod);
  s.end(true);  // locked to a command...
  EXPECT_EQ(s.deadline_ns(), 2 * kPeriod + kPeriod / 4);
  s.begin(s.deadline_ns());
  s.end(false);  // ...which stopped: back to plain periods from the last step
  EXPECT_EQ(s.deadline_ns(), 3 * kPeriod + kPeriod / 4);
}

TEST(StepScheduler, ArrivalRightAfterAPulledInStepWaitsHalfAPeriod) {
  StepScheduler s(kPeriod, true, 0);
  EXPECT_TRUE(s.arrival(kPeriod - kMs));
  EXPECT_TRUE(s.due(kPeriod - kMs));
  s.begin(kPeriod - kMs);
  s.end(true);
  EXPECT_TRUE(s.arrival(kMs + kPeriod - kMs));
  EXPECT_EQ(s.deadline_ns(), kPeriod - kMs + kPeriod / 2);
  EXPECT_FALSE(s.due(kPeriod + 2 * kMs));
  EXPECT_TRUE(s.due(kPeriod - kMs + kPeriod / 2));
  EXPECT_TRUE(s.begin(kPeriod - kMs + kPeriod / 2).pulled_in);
}

TEST(StepScheduler, ArrivalRightAfterAPeriodicStepWaitsHalfAPeriod) {
  StepScheduler s(kPeriod, true, 0);
  s.begin(kPeriod);
  s.end(false);
  EXPECT_TRUE(s.arrival(kPeriod + 100'000));
  EXPECT_FALSE(s.due(kPeriod + 100'000));
  EXPECT_EQ(s.deadline_ns(), kPeriod + kPeriod / 2);
}

TEST(StepScheduler, ALateStepPushesTheNextOneToKeepTheGap) {
  StepScheduler s(kPeriod, false, 0);
  s.begin(kPeriod + 7 * kMs);  // woke 7 ms late
  s.end(false);
  EXPECT_EQ(s.deadline_ns(), kPeriod + 7 * kMs + kPeriod / 2);  // not 2 periods: 3 ms later
  s.begin(s.deadline_ns());
  s.end(false);
  EXPECT_EQ(s.deadline_ns(), 3 * kPeriod);  // back on the grid
}

TEST(StepScheduler, TheStepsTrueStartAndUnscheduledStepsKeepTheGap) {
  StepScheduler s(kPeriod, true, 0);
  EXPECT_EQ(s.earliest_ns(), 0);
  s.begin(kPeriod);
  s.started(kPeriod + kMs);  // the time the core was given, after the scheduler's
  s.end(false);
  EXPECT_EQ(s.earliest_ns(), kPeriod + kMs + kPeriod / 2);
  EXPECT_EQ(s.deadline_ns(), 2 * kPeriod);
  s.started(2 * kPeriod - kMs);  // the command watchdog stepped in between
  EXPECT_EQ(s.deadline_ns(), 2 * kPeriod - kMs + kPeriod / 2);
  EXPECT_FALSE(s.due(2 * kPeriod));
  s.started(0);  // an earlier time never moves the gap back
  EXPECT_EQ(s.earliest_ns(), 2 * kPeriod - kMs + kPeriod / 2);
}

TEST(StepScheduler, PeriodicProfilesIgnoreArrivals) {
  StepScheduler s(kPeriod, false, 0);
  EXPECT_FALSE(s.arrival(kMs));
  EXPECT_EQ(s.deadline_ns(), kPeriod);
}

TEST(StepScheduler, RejectsANonPositivePeriod) {
  EXPECT_THROW(StepScheduler(0, true, 0), std::invalid_argument);
}

}  // namespace
}  // namespace zeus::daemon
