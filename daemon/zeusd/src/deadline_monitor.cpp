#include "zeus/daemon/deadline_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace zeus::daemon {

void LatenessHistogram::record(std::int64_t lateness_ns) {
  const std::int64_t late = std::max<std::int64_t>(lateness_ns, 0);
  const auto bin = static_cast<std::size_t>(late / kBinNs);
  ++bins_[std::min(bin, kBins - 1)];
  ++count_;
  max_ns_ = std::max(max_ns_, late);
}

void LatenessHistogram::add(const LatenessHistogram& other) {
  for (std::size_t i = 0; i < kBins; ++i) bins_[i] += other.bins_[i];
  count_ += other.count_;
  max_ns_ = std::max(max_ns_, other.max_ns_);
}

std::int64_t LatenessHistogram::quantile_ns(double q) const {
  if (count_ == 0) return 0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_) - 1e-9));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kBins; ++i) {
    seen += bins_[i];
    if (seen >= std::max<std::uint64_t>(rank, 1)) {
      if (i == kBins - 1) return max_ns_;
      return std::min(static_cast<std::int64_t>(i + 1) * kBinNs, max_ns_);
    }
  }
  return max_ns_;
}

bool DeadlineMonitor::record(const TickTiming& tick) {
  ++stats_.ticks;
  const std::uint64_t skipped = tick.expirations > 1 ? tick.expirations - 1 : 0;
  stats_.missed_ticks += skipped;
  stats_.last_wake_latency_ns = tick.started_ns - tick.deadline_ns;
  stats_.max_wake_latency_ns = std::max(stats_.max_wake_latency_ns, stats_.last_wake_latency_ns);
  stats_.last_work_ns = tick.finished_ns - tick.started_ns;
  stats_.max_work_ns = std::max(stats_.max_work_ns, stats_.last_work_ns);
  stats_.last_finished_ns = tick.finished_ns;
  stats_.lateness.record(stats_.last_wake_latency_ns +
                         static_cast<std::int64_t>(skipped) * period_ns_);
  // The work for a tick must be done before the next one is due.
  const bool overran = skipped > 0 || tick.finished_ns > tick.deadline_ns + period_ns_;
  if (overran) {
    ++stats_.overruns;
    ++stats_.overrun_streak;
  } else {
    stats_.overrun_streak = 0;
  }
  return overran;
}

}  // namespace zeus::daemon
