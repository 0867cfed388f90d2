#include "zeus/daemon/deadline_monitor.hpp"

#include <algorithm>

namespace zeus::daemon {

bool DeadlineMonitor::record(const TickTiming& tick) {
  ++stats_.ticks;
  const std::uint64_t skipped = tick.expirations > 1 ? tick.expirations - 1 : 0;
  stats_.missed_ticks += skipped;
  stats_.last_wake_latency_ns = tick.started_ns - tick.deadline_ns;
  stats_.max_wake_latency_ns = std::max(stats_.max_wake_latency_ns, stats_.last_wake_latency_ns);
  stats_.last_work_ns = tick.finished_ns - tick.started_ns;
  stats_.max_work_ns = std::max(stats_.max_work_ns, stats_.last_work_ns);
  stats_.last_finished_ns = tick.finished_ns;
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
