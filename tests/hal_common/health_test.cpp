#include "zeus/hal/health.hpp"

#include <gtest/gtest.h>

namespace zeus::hal {
namespace {

constexpr std::int64_t kMs = 1'000'000;

struct Verdict {
  HealthStatus status;
  std::string detail;
};

// A 10 Hz reader started at t=0, its thread last back at `heartbeat`, judged at `now`.
Verdict judge(std::int64_t now, std::int64_t last_sample, double measured_hz,
              std::int64_t heartbeat, bool running = true, bool finished = false,
              bool lossy = false) {
  DriverHealth h;
  h.expected_rate_hz = 10.0;
  h.measured_rate_hz = measured_hz;
  h.last_sample_ns = last_sample;
  judge_reading_thread(h, {running, finished, 0, heartbeat, 500 * kMs, "stuck in read"}, now,
                       lossy);
  return {h.status, h.detail};
}

TEST(JudgeReadingThread, EachVerdictAtItsBound) {
  const std::int64_t t = 5000 * kMs;
  EXPECT_EQ(judge(t, t - 100 * kMs, 10.0, t).status, HealthStatus::kOk);
  EXPECT_EQ(judge(t, t - 200 * kMs, 10.0, t).status, HealthStatus::kOk);  // 2 periods
  EXPECT_EQ(judge(t, t - 200 * kMs - 1, 10.0, t).status, HealthStatus::kStale);
  EXPECT_EQ(judge(t, 0, 0.0, t).status, HealthStatus::kStale);          // running, nothing yet
  EXPECT_EQ(judge(t, t - 10 * kMs, 8.0, t).status, HealthStatus::kOk);  // 80% of the rate
  EXPECT_EQ(judge(t, t - 10 * kMs, 7.9, t).status, HealthStatus::kDegraded);
  EXPECT_EQ(judge(1000 * kMs, 990 * kMs, 1.0, 1000 * kMs).status, HealthStatus::kOk);  // warming up
  EXPECT_EQ(judge(t, t - 10 * kMs, 10.0, t, true, false, true).status, HealthStatus::kDegraded);
  EXPECT_EQ(judge(t, t - 10 * kMs, 10.0, t - 500 * kMs).status, HealthStatus::kOk);
  const auto hung = judge(t, t - 10 * kMs, 10.0, t - 500 * kMs - 1);
  EXPECT_EQ(hung.status, HealthStatus::kDead);
  EXPECT_EQ(hung.detail, "stuck in read");
  EXPECT_EQ(judge(t, t, 10.0, t, false).detail, "not running");
  EXPECT_EQ(judge(t, t, 10.0, t, false, true).detail, "replay finished");
  EXPECT_EQ(judge(t, t, 10.0, t, false, true).status, HealthStatus::kDead);
}

}  // namespace
}  // namespace zeus::hal
