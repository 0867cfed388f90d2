#include "zeus/daemon/driver_worker.hpp"

#include <fmt/format.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <exception>

#include "zeus/daemon/event_loop.hpp"
#include "zeus/hal/backoff.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/hal/priority_mutex.hpp"

namespace zeus::daemon {

// Lives as long as the longer of worker and thread: an abandoned thread keeps it alive.
struct DriverWorker::Shared {
  std::unique_ptr<Driver> driver;
  std::atomic<bool> stop{false};
  std::atomic<std::int64_t> heartbeat_ns{0};
  std::atomic<std::uint64_t> restarts{0};
  mutable hal::PriorityMutex mutex;
  std::condition_variable_any finished_cv;
  bool finished = false;
  zeus::hal::DriverHealth health;  // guarded by mutex
};

DriverWorker::DriverWorker(std::unique_ptr<Driver> driver, std::int64_t stall_timeout_ns,
                           int nice_increment)
    : name_(driver->name()),
      stall_timeout_ns_(stall_timeout_ns),
      nice_increment_(std::max(nice_increment, 0)),
      shared_(std::make_shared<Shared>()) {
  shared_->health.name = name_;
  shared_->health.detail = "not started";
  shared_->driver = std::move(driver);
}

DriverWorker::~DriverWorker() {
  stop();
}

void DriverWorker::start() {
  if (thread_.joinable()) return;
  shared_->heartbeat_ns = hal::monotonic_ns();
  thread_ = std::thread([shared = shared_, increment = nice_increment_] {
    if (increment > 0) lower_priority(increment);
    run(shared);
  });
}

// Linux keeps a nice value per thread: only this worker thread is lowered. Raising a nice
// value needs no privilege, so this cannot fail for lack of one; if it fails anyway the worker
// simply runs at the process's priority.
void DriverWorker::lower_priority(int increment) {
  const auto tid = static_cast<id_t>(::syscall(SYS_gettid));
  errno = 0;
  const int current = ::getpriority(PRIO_PROCESS, tid);
  if (errno == 0) ::setpriority(PRIO_PROCESS, tid, std::min(current + increment, 19));
}

void DriverWorker::run(const std::shared_ptr<Shared>& shared) {
  hal::Backoff backoff(100'000'000, 2'000'000'000);
  while (!shared->stop.load()) {
    try {
      shared->driver->poll(std::chrono::milliseconds(50));
      const std::int64_t now = hal::monotonic_ns();
      zeus::hal::DriverHealth health = shared->driver->health(now);
      shared->heartbeat_ns = now;
      std::lock_guard lock(shared->mutex);
      shared->health = std::move(health);
      backoff.reset();
    } catch (const std::exception& e) {
      {
        std::lock_guard lock(shared->mutex);
        shared->health.status = zeus::hal::HealthStatus::kDead;
        shared->health.detail = fmt::format("driver error: {}", e.what());
        ++shared->health.errors;
      }
      ++shared->restarts;
      // Sleep in small steps so stop() is honoured promptly during the back-off.
      const auto until =
          std::chrono::steady_clock::now() + std::chrono::nanoseconds(backoff.next_ns());
      while (!shared->stop.load() && std::chrono::steady_clock::now() < until) {
        shared->heartbeat_ns = hal::monotonic_ns();
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
  }
  std::lock_guard lock(shared->mutex);
  shared->finished = true;
  shared->finished_cv.notify_all();
}

void DriverWorker::stop(std::chrono::milliseconds grace) {
  if (!thread_.joinable()) return;
  shared_->stop = true;
  std::unique_lock lock(shared_->mutex);
  const bool done = shared_->finished_cv.wait_for(lock, grace, [&] { return shared_->finished; });
  lock.unlock();
  if (done) {
    thread_.join();
  } else {
    thread_.detach();  // the thread holds its own reference to shared_, so this is safe
  }
}

std::uint64_t DriverWorker::restarts() const {
  return shared_->restarts.load();
}

zeus::hal::DriverHealth DriverWorker::snapshot(std::int64_t now_ns,
                                               std::int64_t stale_horizon_ns) const {
  zeus::hal::DriverHealth health;
  {
    std::lock_guard lock(shared_->mutex);
    health = shared_->health;
  }
  const std::int64_t silent_ns = now_ns - shared_->heartbeat_ns.load();
  if (thread_.joinable() && silent_ns > stall_timeout_ns_) {
    health.status = zeus::hal::HealthStatus::kDead;
    health.detail = fmt::format("driver thread stalled for {} ms", silent_ns / 1'000'000);
  } else if (!thread_.joinable()) {
    health.status = zeus::hal::HealthStatus::kDead;
  } else if ((health.status == zeus::hal::HealthStatus::kOk ||
              health.status == zeus::hal::HealthStatus::kDegraded) &&
             zeus::hal::status_from_age(now_ns + stale_horizon_ns, health.last_sample_ns,
                                        health.expected_rate_hz) ==
                 zeus::hal::HealthStatus::kStale) {
    // The driver's own verdict is as old as its last poll (up to one poll timeout); judge the
    // sample's age at the control loop's horizon, so "stale within 2x the period" holds.
    // The driver's own detail (e.g. the checksum errors that kept it from a sample) stays:
    // it says why nothing arrived.
    health.status = zeus::hal::HealthStatus::kStale;
    const auto age_ms = (now_ns - health.last_sample_ns) / 1'000'000;
    health.detail = health.detail.empty()
                        ? fmt::format("no sample for {} ms", age_ms)
                        : fmt::format("no sample for {} ms; {}", age_ms, health.detail);
  }
  return health;
}

}  // namespace zeus::daemon
