// Real-time scheduling of zeusd's control path (control.realtime_priority): the control thread
// and Cyclone's receive threads, which deliver commands and step them on arrival, run
// SCHED_FIFO; every other thread (Cyclone's timers and delivery queues, the drivers) keeps
// normal scheduling. Cyclone 0.10's XML can schedule only "recv", not "recvUC", so zeusd finds
// the receive threads by name among the threads Cyclone started while the link was opened.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <set>
#include <string>

#include "zeus/daemon/config.hpp"

namespace zeus::daemon {

// The stack of every thread zeusd starts, its own, Cyclone's and the libraries' alike (glibc's
// default is RLIMIT_STACK, usually 8 MiB). Memory locking faults each thread's stack in whole:
// at 8 MiB the 13 threads of a bench's zeusd held 104 MiB of locked memory. Unlocked, the
// deepest of them had touched 84 KiB of its stack after 20 s of a bench (every driver, the
// link, the logger and Cyclone's threads). The control thread is the main thread, whose stack
// is the process's own.
inline constexpr std::size_t kThreadStackBytes = std::size_t{1} << 20;

// Makes `bytes` the default stack of threads started from now on (pthread_setattr_default_np;
// a thread asking for a size of its own keeps it). Call it before any thread starts. Returns
// 0 or the error number.
int limit_thread_stacks(std::size_t bytes = kThreadStackBytes);

// The threads of this process that are not in `before` (a process_thread_ids() listing): the
// ones started since. Cyclone is the only one starting threads while the link is opened.
std::set<pid_t> threads_started_since(const std::set<pid_t>& before);

// The names Cyclone's receive threads give themselves.
bool is_dds_receive_thread(const std::string& name);

// Runs the calling thread (the control thread: call it once every other thread exists, so none
// inherits the policy) and the receive threads among `dds_threads` at SCHED_FIFO
// config.realtime_priority; 0 changes nothing. A thread not yet named after 2 s is left at
// normal scheduling (warned). Throws StartupError naming the key, the value, the thread and the
// kernel's reason when a thread cannot have it.
void apply_realtime_priority(const DaemonConfig& config, const std::set<pid_t>& dds_threads);

}  // namespace zeus::daemon
