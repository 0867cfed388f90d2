// Measures the control loop against its schedule. Pure (times are passed in) so the overrun
// rules are unit-tested without sleeping. A tick overruns when it starts a full period late
// (the timer reported missed expirations) or its work does not finish before the next
// deadline; the count goes to the safety core and the streak gates the systemd watchdog.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace zeus::daemon {

struct TickTiming {
  std::int64_t deadline_ns = 0;   // when the tick was due
  std::int64_t started_ns = 0;    // when the loop woke for it
  std::int64_t finished_ns = 0;   // when its work (read, step, send) was done
  std::uint64_t expirations = 1;  // timer expirations consumed (> 1: ticks were skipped)
};

// How late steps start (wake time minus deadline, plus a period for each skipped tick): a
// fixed histogram of 10 us bins up to 20 ms, so the control thread records a step without
// allocating and the status line can say p50/p99 under load. Later than 20 ms lands in the
// last bin; the exact maximum is kept beside it.
class LatenessHistogram {
 public:
  static constexpr std::int64_t kBinNs = 10'000;
  static constexpr std::size_t kBins = 2000;

  void record(std::int64_t lateness_ns);
  // Adds another histogram's counts (the figures of several threads as one).
  void add(const LatenessHistogram& other);
  std::uint64_t count() const { return count_; }
  std::int64_t max_ns() const { return max_ns_; }
  // The upper edge of the bin holding the q-quantile (0 < q <= 1), capped at the maximum;
  // 0 before any step.
  std::int64_t quantile_ns(double q) const;

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

struct LoopStats {
  std::uint64_t ticks = 0;
  std::uint64_t overruns = 0;        // ticks that missed their deadline
  std::uint64_t missed_ticks = 0;    // expirations skipped entirely
  std::uint32_t overrun_streak = 0;  // consecutive overrunning ticks, 0 after a good one
  std::int64_t last_wake_latency_ns = 0;
  std::int64_t max_wake_latency_ns = 0;
  std::int64_t last_work_ns = 0;
  std::int64_t max_work_ns = 0;
  std::int64_t last_finished_ns = 0;
  LatenessHistogram lateness;
};

class DeadlineMonitor {
 public:
  explicit DeadlineMonitor(std::int64_t period_ns) : period_ns_(period_ns) {}
  // Records one tick; returns true when it overran.
  bool record(const TickTiming& tick);
  const LoopStats& stats() const { return stats_; }
  std::int64_t period_ns() const { return period_ns_; }

 private:
  std::int64_t period_ns_;
  LoopStats stats_;
};

// Decides whether zeusd may tell systemd "I am alive". Only a loop that ticked recently and is
// not stuck in an overrun streak is healthy; otherwise systemd's watchdog is allowed to fire.
struct WatchdogGate {
  std::int64_t period_ns = 10'000'000;
  std::uint32_t max_overrun_streak = 10;
  int max_silent_periods = 3;

  bool healthy(const LoopStats& stats, std::int64_t now_ns) const {
    if (stats.ticks == 0) return false;
    if (now_ns - stats.last_finished_ns > max_silent_periods * period_ns) return false;
    return stats.overrun_streak < max_overrun_streak;
  }
};

}  // namespace zeus::daemon
