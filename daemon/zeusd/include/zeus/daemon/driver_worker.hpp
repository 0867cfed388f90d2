// Runs one sensor driver on its own thread so a driver that blocks, hangs or crashes cannot
// delay a control tick. The control loop only ever reads a health snapshot under a short lock;
// a worker that stops making progress is reported dead (stall detection), which the safety core
// then reacts to as configured.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "zeus/hal/health.hpp"

namespace zeus::daemon {

// What a driver adapter implements (one per hal device kind).
class Driver {
 public:
  virtual ~Driver() = default;
  virtual const std::string& name() const = 0;
  // Reads whatever arrived within `timeout` and forwards it (e.g. to the DDS link). Throwing
  // marks the driver dead; the worker retries after a back-off.
  virtual void poll(std::chrono::milliseconds timeout) = 0;
  virtual zeus::hal::DriverHealth health(std::int64_t now_ns) const = 0;
};

class DriverWorker {
 public:
  // `nice_increment` > 0 runs the worker below the process's priority (the control thread
  // must win the CPU over a worker publishing a 2 MB cloud); never raises it.
  DriverWorker(std::unique_ptr<Driver> driver, std::int64_t stall_timeout_ns,
               int nice_increment = 0);
  ~DriverWorker();
  DriverWorker(const DriverWorker&) = delete;
  DriverWorker& operator=(const DriverWorker&) = delete;

  void start();
  // Asks the thread to finish and waits up to `grace`; a hung driver is abandoned (its thread
  // detached, its object leaked on purpose) so shutdown cannot hang behind it.
  void stop(std::chrono::milliseconds grace = std::chrono::milliseconds(1000));

  const std::string& name() const { return name_; }
  // The driver's last health, downgraded to kDead when the worker has stalled. Staleness is
  // judged `stale_horizon_ns` ahead of now: the control loop passes its period, so a sample
  // that will be over 2 periods old before the next tick is stale at this one, and the fault
  // is raised within 2 periods, not up to one tick later.
  zeus::hal::DriverHealth snapshot(std::int64_t now_ns, std::int64_t stale_horizon_ns = 0) const;
  std::uint64_t restarts() const;

 private:
  struct Shared;
  static void run(const std::shared_ptr<Shared>& shared);
  static void lower_priority(int increment);

  std::string name_;
  std::int64_t stall_timeout_ns_;
  int nice_increment_;
  std::shared_ptr<Shared> shared_;
  std::thread thread_;
};

}  // namespace zeus::daemon
