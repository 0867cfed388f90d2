// The machine's own jitter, measured in the same run as a timing test: a thread at SCHED_FIFO
// (zeusd's priority, where permitted) wakes every 1 ms on an absolute deadline and records how
// late each wake-up was. When the whole machine stalls (a hypervisor taking the CPUs away, a
// host-wide reclaim), every process stalls with it, zeusd included; the probe tells that run
// apart from one where zeusd alone missed its period.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace zeus::itest {

class JitterProbe {
 public:
  struct Figures {
    std::int64_t wakeups = 0;
    std::int64_t p50_us = 0, p99_us = 0, max_us = 0;
    std::int64_t worst_at_ns =
        0;  // CLOCK_REALTIME of the latest wake-up (the max), to find it in the logs
  };

  // `fifo_priority`: the probe thread's SCHED_FIFO priority (normal scheduling where the kernel
  // does not permit it; figures() then says so through realtime()).
  explicit JitterProbe(int fifo_priority);
  ~JitterProbe();
  JitterProbe(const JitterProbe&) = delete;
  JitterProbe& operator=(const JitterProbe&) = delete;

  // Stops the thread (idempotent) and returns the figures since the start.
  Figures stop();
  bool realtime() const { return realtime_; }
  static std::string describe(const Figures& figures);

 private:
  void run(int fifo_priority);
  std::atomic<bool> stop_{false};
  std::atomic<bool> realtime_{false};
  std::vector<std::int64_t> late_us_;  // written by the thread only until it is joined
  std::int64_t worst_at_ns_ = 0;
  std::int64_t worst_us_ = -1;
  std::thread thread_;
};

}  // namespace zeus::itest
