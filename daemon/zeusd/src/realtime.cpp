#include "zeus/daemon/realtime.hpp"

#include <fmt/format.h>
#include <pthread.h>
#include <sched.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <system_error>

#include "zeus/daemon/daemon.hpp"
#include "zeus/daemon/logging.hpp"
#include "zeus/daemon/memory_lock.hpp"
#include "zeus/daemon/process_threads.hpp"

namespace zeus::daemon {

namespace {

// Touches this much of the calling thread's stack once, so a deep call on the control path
// never takes a page fault (with the memory locked, the pages then stay).
constexpr std::size_t kPrefaultedStackBytes = 256 * 1024;

[[gnu::noinline]] void prefault_stack() {
  volatile unsigned char stack[kPrefaultedStackBytes];
  for (std::size_t i = 0; i < sizeof(stack); i += 4096) stack[i] = 0;
}

}  // namespace

int limit_thread_stacks(std::size_t bytes) {
  pthread_attr_t attr;
  if (const int e = ::pthread_getattr_default_np(&attr); e != 0) return e;
  int e = ::pthread_attr_setstacksize(&attr, bytes);
  if (e == 0) e = ::pthread_setattr_default_np(&attr);
  ::pthread_attr_destroy(&attr);
  return e;
}

std::set<pid_t> threads_started_since(const std::set<pid_t>& before) {
  std::set<pid_t> started;
  for (const pid_t tid : process_thread_ids()) {
    if (!before.contains(tid)) started.insert(tid);
  }
  return started;
}

bool is_dds_receive_thread(const std::string& name) {
  return name == "recv" || name == "recvUC" || name == "recvMC";
}

void apply_realtime_priority(const DaemonConfig& config, const std::set<pid_t>& dds_threads) {
  if (config.realtime_priority == 0) return;
  sched_param param{};
  param.sched_priority = static_cast<int>(config.realtime_priority);
  const auto refuse_at = [&](const std::string& thread, int err, int priority) {
    return StartupError(fmt::format(
        "{}: key 'control.realtime_priority': value {}: cannot run the {} at SCHED_FIFO {}: {} "
        "(needs CAP_SYS_NICE or RLIMIT_RTPRIO >= {}; 0 = normal scheduling)",
        config.source.string(), config.realtime_priority, thread, priority, std::strerror(err),
        config.realtime_priority));
  };
  const auto refuse = [&](const std::string& thread, int err) {
    return refuse_at(thread, err, param.sched_priority);
  };
  if (const int err = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param); err != 0) {
    throw refuse("control thread", err);
  }
  // Cyclone's threads name themselves once they run: one not yet scheduled still has the
  // creator's name and would be missed (seen under load: recvUC left at normal scheduling).
  const std::string creator = thread_name(::getpid());
  if (!wait_until_named(dds_threads, creator, std::chrono::seconds(2))) {
    spdlog::warn("realtime_priority dds_threads_unnamed_after_s=2 (left at normal scheduling)");
  }
  int receive_threads = 0;
  for (const pid_t tid : dds_threads) {
    const std::string name = thread_name(tid);
    if (!is_dds_receive_thread(name)) continue;
    if (::sched_setscheduler(tid, SCHED_FIFO, &param) != 0) {
      throw refuse("DDS receive thread " + name, errno);
    }
    ++receive_threads;
  }
  // The logger's writer thread holds the queue the control thread appends to: just above
  // normal scheduling, so no ordinary process preempts it while it holds that lock (it is
  // idle or blocked in write(2) the rest of the time, and below every thread that times).
  if (const pid_t writer = log_writer_thread_id(); writer != 0) {
    sched_param lowest{};
    lowest.sched_priority = 1;
    if (::sched_setscheduler(writer, SCHED_FIFO, &lowest) != 0) {
      throw refuse_at("log writer thread", errno, lowest.sched_priority);
    }
  }
  // Locked after the threads exist, so their stacks are locked too (and whatever is mapped
  // later, the drivers' buffers included); the libraries only the camera driver's OpenCV needs
  // are locked as they are first touched (zeus/daemon/memory_lock.hpp).
  MemoryLockReport locked;
  try {
    locked = lock_memory();
  } catch (const std::system_error& e) {
    throw StartupError(fmt::format(
        "{}: key 'control.realtime_priority': value {}: cannot lock zeusd's memory ({}) (needs "
        "CAP_IPC_LOCK or a large enough RLIMIT_MEMLOCK, LimitMEMLOCK= in a unit)",
        config.source.string(), config.realtime_priority, e.what()));
  }
  prefault_stack();
  spdlog::info(
      "realtime_priority policy=SCHED_FIFO priority={} dds_receive_threads={} memory_locked=1 "
      "faulted_in_kib={} locked_on_first_touch_kib={} (libraries={}, only the drivers use them) "
      "stack_prefaulted_kib={}",
      config.realtime_priority, receive_threads, locked.populated_kib, locked.on_fault_kib,
      locked.off_path_objects, kPrefaultedStackBytes / 1024);
}

}  // namespace zeus::daemon
