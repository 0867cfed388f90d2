#include "support/jitter_probe.hpp"

#include <fmt/format.h>
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>

namespace zeus::itest {

namespace {

constexpr std::int64_t kPeriodNs = 1'000'000;
constexpr std::int64_t kNsPerS = 1'000'000'000;

std::int64_t now_ns(clockid_t clock) {
  timespec t{};
  ::clock_gettime(clock, &t);
  return static_cast<std::int64_t>(t.tv_sec) * kNsPerS + t.tv_nsec;
}

timespec to_timespec(std::int64_t ns) {
  return timespec{static_cast<time_t>(ns / kNsPerS), static_cast<long>(ns % kNsPerS)};
}

std::int64_t percentile(std::vector<std::int64_t> values, double q) {
  if (values.empty()) return 0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

}  // namespace

JitterProbe::JitterProbe(int fifo_priority) {
  // 1 kHz for two minutes at most before it is stopped: allocated and touched once, so the loop
  // never allocates nor takes a page fault on its buffer.
  late_us_.assign(120'000, 0);
  late_us_.clear();
  thread_ = std::thread([this, fifo_priority] { run(fifo_priority); });
}

JitterProbe::~JitterProbe() {
  stop();
}

void JitterProbe::run(int fifo_priority) {
  sched_param param{};
  param.sched_priority = fifo_priority;
  realtime_ = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param) == 0;
  std::int64_t deadline = now_ns(CLOCK_MONOTONIC) + kPeriodNs;
  while (!stop_.load(std::memory_order_relaxed)) {
    const timespec wake = to_timespec(deadline);
    ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr);
    const std::int64_t late_us = (now_ns(CLOCK_MONOTONIC) - deadline) / 1000;
    if (late_us_.size() < late_us_.capacity()) late_us_.push_back(late_us);
    if (late_us > worst_us_) {
      worst_us_ = late_us;
      worst_at_ns_ = now_ns(CLOCK_REALTIME);
    }
    // The next deadline from the schedule, not from the late wake-up: a stall shows once as
    // its full length instead of as many small late periods.
    deadline += kPeriodNs;
    const std::int64_t now = now_ns(CLOCK_MONOTONIC);
    if (deadline < now) deadline = now + kPeriodNs - (now - deadline) % kPeriodNs;
  }
}

JitterProbe::Figures JitterProbe::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  Figures f;
  f.wakeups = static_cast<std::int64_t>(late_us_.size());
  f.p50_us = percentile(late_us_, 0.50);
  f.p99_us = percentile(late_us_, 0.99);
  f.max_us = std::max<std::int64_t>(worst_us_, 0);
  f.worst_at_ns = worst_at_ns_;
  return f;
}

std::string JitterProbe::describe(const Figures& f) {
  const auto at_s = f.worst_at_ns / kNsPerS;
  const auto at_us = (f.worst_at_ns % kNsPerS) / 1000;
  return fmt::format("{} wake-ups every 1 ms: late p50 {} us, p99 {} us, max {} us (at {}.{:06} s)",
                     f.wakeups, f.p50_us, f.p99_us, f.max_us, at_s, at_us);
}

}  // namespace zeus::itest
