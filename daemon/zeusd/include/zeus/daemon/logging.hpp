// spdlog set-up for zeusd: "text" for people, "json" (one object per line) for journald/jq.
// Messages are written as `event key=value ...` so both formats stay grep- and parse-friendly.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <string>

namespace zeus::daemon {

// Lines the async logger holds before it drops the oldest.
inline constexpr std::size_t kLogQueueLines = 8192;

// Installs the default logger (stderr, written asynchronously from a bounded queue). Throws
// std::invalid_argument on an unknown level/format.
void setup_logging(const std::string& level, const std::string& format);

// The kernel thread id of the asynchronous logger's writer thread (0 before setup_logging):
// with control.realtime_priority it runs at SCHED_FIFO 1, so a normally scheduled process can
// never preempt it while it holds the queue the control thread appends to.
pid_t log_writer_thread_id();
// Writes everything queued and stops the writer thread: call before the process exits.
void flush_logging();

}  // namespace zeus::daemon
