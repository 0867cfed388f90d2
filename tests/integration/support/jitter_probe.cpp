#include "support/jitter_probe.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cstdint>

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

}  // namespace

JitterProbe::JitterProbe(int fifo_priority) {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  ::sched_getaffinity(0, sizeof allowed, &allowed);
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (!CPU_ISSET(c, &allowed)) continue;
    auto cpu = std::make_unique<Cpu>();
    cpu->cpu = c;
    cpu->stalls.reserve(kMaxStalls);
    cpus_.push_back(std::move(cpu));
  }
  for (auto& cpu : cpus_)
    cpu->thread = std::thread([this, &c = *cpu, fifo_priority] { run(c, fifo_priority); });
}

JitterProbe::~JitterProbe() {
  stop();
}

void JitterProbe::run(Cpu& cpu, int fifo_priority) {
  cpu_set_t only;
  CPU_ZERO(&only);
  CPU_SET(cpu.cpu, &only);
  ::pthread_setaffinity_np(::pthread_self(), sizeof only, &only);
  sched_param param{};
  param.sched_priority = fifo_priority;
  if (::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param) != 0) realtime_ = false;
  std::int64_t deadline = now_ns(CLOCK_MONOTONIC) + kPeriodNs;
  while (!stop_.load(std::memory_order_relaxed)) {
    const timespec wake = to_timespec(deadline);
    ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr);
    const std::int64_t late_us = (now_ns(CLOCK_MONOTONIC) - deadline) / 1000;
    cpu.lateness.record(late_us * 1000);
    if (late_us > cpu.worst_us) {
      cpu.worst_us = late_us;
      cpu.worst_at_ns = now_ns(CLOCK_REALTIME);
    }
    if (late_us >= stall_threshold_us_.load(std::memory_order_relaxed) &&
        cpu.stalls.size() < kMaxStalls)
      cpu.stalls.push_back({cpu.cpu, late_us, now_ns(CLOCK_REALTIME)});
    // The next deadline from the schedule, not from the late wake-up: a stall shows once as
    // its full length instead of as many small late periods.
    deadline += kPeriodNs;
    const std::int64_t now = now_ns(CLOCK_MONOTONIC);
    if (deadline < now) deadline = now + kPeriodNs - (now - deadline) % kPeriodNs;
  }
}

JitterProbe::Figures JitterProbe::stop() {
  stop_ = true;
  daemon::LatenessHistogram all;
  Figures f;
  for (auto& cpu : cpus_) {
    if (cpu->thread.joinable()) cpu->thread.join();
    all.add(cpu->lateness);
    const std::int64_t worst = std::max<std::int64_t>(cpu->worst_us, 0);
    f.max_us_per_cpu.push_back(worst);
    if (f.worst_cpu < 0 || worst > f.max_us) {
      f.max_us = worst;
      f.worst_at_ns = cpu->worst_at_ns;
      f.worst_cpu = cpu->cpu;
    }
  }
  f.wakeups = static_cast<std::int64_t>(all.count());
  f.p50_us = all.quantile_ns(0.50) / 1000;
  f.p99_us = all.quantile_ns(0.99) / 1000;
  return f;
}

std::vector<JitterProbe::Stall> JitterProbe::stalls() const {
  std::vector<Stall> all;
  for (const auto& cpu : cpus_) all.insert(all.end(), cpu->stalls.begin(), cpu->stalls.end());
  std::sort(all.begin(), all.end(),
            [](const Stall& a, const Stall& b) { return a.at_ns < b.at_ns; });
  return all;
}

std::string JitterProbe::describe(const Figures& f) {
  const auto at_s = f.worst_at_ns / kNsPerS;
  const auto at_us = (f.worst_at_ns % kNsPerS) / 1000;
  return fmt::format(
      "{} wake-ups every 1 ms on {} CPUs: late p50 {} us, p99 {} us, max {} us (CPU {}, at "
      "{}.{:06} s; per CPU max {} us)",
      f.wakeups, f.max_us_per_cpu.size(), f.p50_us, f.p99_us, f.max_us, f.worst_cpu, at_s, at_us,
      fmt::join(f.max_us_per_cpu, "/"));
}

}  // namespace zeus::itest
