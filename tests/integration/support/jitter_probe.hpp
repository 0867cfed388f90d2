// The machine's own jitter, measured in the same run as a timing test: one thread per CPU,
// pinned to it, at SCHED_FIFO (zeusd's priority, where permitted) wakes every 1 ms on an
// absolute deadline and records how late each wake-up was. When a CPU stalls (a hypervisor
// taking a virtual CPU away — seen here as exactly 100 ms, a host's CPU-quota period — or a
// long non-preemptible kernel section), every thread queued on it stalls, zeusd included; the
// probe on that CPU tells that run apart from one where zeusd alone missed its period. One
// unpinned thread would miss a stall of the CPU it is not on.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "zeus/daemon/deadline_monitor.hpp"

namespace zeus::itest {

class JitterProbe {
 public:
  struct Figures {
    std::int64_t wakeups = 0;
    std::int64_t p50_us = 0, p99_us = 0, max_us = 0;
    std::int64_t worst_at_ns =
        0;  // CLOCK_REALTIME of the latest wake-up (the max), to find it in the logs
    int worst_cpu = -1;
    std::vector<std::int64_t> max_us_per_cpu;  // in the order of the CPUs probed
  };

  // `fifo_priority`: the probe thread's SCHED_FIFO priority (normal scheduling where the kernel
  // does not permit it; figures() then says so through realtime()).
  explicit JitterProbe(int fifo_priority);
  ~JitterProbe();
  JitterProbe(const JitterProbe&) = delete;
  JitterProbe& operator=(const JitterProbe&) = delete;

  // Every wake-up at least `threshold_us` late, with its CPU and CLOCK_REALTIME (the first
  // kMaxStalls of them): what a long run correlates with the logs.
  struct Stall {
    int cpu;
    std::int64_t late_us;
    std::int64_t at_ns;
  };
  static constexpr std::size_t kMaxStalls = 4096;
  void record_stalls_from(std::int64_t threshold_us) { stall_threshold_us_ = threshold_us; }

  // Stops the threads (idempotent) and returns the figures since the start.
  Figures stop();
  // After stop(): the stalls of every CPU, in time order.
  std::vector<Stall> stalls() const;
  bool realtime() const { return realtime_; }
  static std::string describe(const Figures& figures);

 private:
  struct Cpu {
    int cpu = 0;
    // Every wake-up of the whole run (10 us bins to 20 ms, fixed size: no allocation in the
    // loop); written by its thread only until it is joined.
    daemon::LatenessHistogram lateness;
    std::int64_t worst_at_ns = 0;
    std::int64_t worst_us = -1;
    std::vector<Stall> stalls;  // reserved to kMaxStalls
    std::thread thread;
  };
  void run(Cpu& cpu, int fifo_priority);
  std::atomic<bool> stop_{false};
  std::atomic<bool> realtime_{true};
  std::atomic<std::int64_t> stall_threshold_us_{INT64_MAX};
  std::vector<std::unique_ptr<Cpu>> cpus_;
};

}  // namespace zeus::itest
