#include "zeus/daemon/driver_worker.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <stdexcept>
#include <string>
#include <utility>

#include "zeus/daemon/event_loop.hpp"
#include "zeus/hal/clock.hpp"

namespace zeus::daemon {
namespace {

using namespace std::chrono_literals;

// A driver whose behaviour the test switches at run time: healthy, throwing or hung.
class ScriptedDriver : public Driver {
 public:
  enum class Mode { kHealthy, kThrow, kHang };
  explicit ScriptedDriver(std::atomic<Mode>& mode) : mode_(mode) {}
  const std::string& name() const override { return name_; }
  void poll(std::chrono::milliseconds timeout) override {
    switch (mode_.load()) {
      case Mode::kHealthy:
        std::this_thread::sleep_for(std::min(timeout, std::chrono::milliseconds(5)));
        ++samples_;
        return;
      case Mode::kThrow:
        throw std::runtime_error("device unplugged");
      case Mode::kHang:
        while (mode_.load() == Mode::kHang) std::this_thread::sleep_for(1ms);
        return;
    }
  }
  zeus::hal::DriverHealth health(std::int64_t now_ns) const override {
    zeus::hal::DriverHealth h;
    h.name = name_;
    h.samples = samples_;
    h.last_sample_ns = now_ns;
    h.status = zeus::hal::HealthStatus::kOk;
    return h;
  }

 private:
  std::string name_ = "scripted";
  std::atomic<Mode>& mode_;
  std::uint64_t samples_ = 0;
};

template <typename Pred>
bool eventually(Pred pred, std::chrono::milliseconds limit = 2000ms) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return pred();
}

TEST(DriverWorker, ReportsDeadBeforeStart) {
  std::atomic mode{ScriptedDriver::Mode::kHealthy};
  DriverWorker worker(std::make_unique<ScriptedDriver>(mode), 100'000'000);
  EXPECT_EQ(worker.snapshot(hal::monotonic_ns()).status, zeus::hal::HealthStatus::kDead);
}

TEST(DriverWorker, HealthyDriverIsOk) {
  std::atomic mode{ScriptedDriver::Mode::kHealthy};
  DriverWorker worker(std::make_unique<ScriptedDriver>(mode), 100'000'000);
  worker.start();
  EXPECT_TRUE(eventually([&] {
    const auto h = worker.snapshot(hal::monotonic_ns());
    return h.status == zeus::hal::HealthStatus::kOk && h.samples > 3;
  }));
  EXPECT_EQ(worker.snapshot(hal::monotonic_ns()).name, "scripted");
}

TEST(DriverWorker, HungDriverIsReportedDeadAndDoesNotBlockTheReader) {
  std::atomic mode{ScriptedDriver::Mode::kHealthy};
  DriverWorker worker(std::make_unique<ScriptedDriver>(mode), 50'000'000);
  worker.start();
  ASSERT_TRUE(eventually(
      [&] { return worker.snapshot(hal::monotonic_ns()).status == zeus::hal::HealthStatus::kOk; }));
  mode = ScriptedDriver::Mode::kHang;
  EXPECT_TRUE(eventually([&] {
    const auto h = worker.snapshot(hal::monotonic_ns());
    return h.status == zeus::hal::HealthStatus::kDead &&
           h.detail.find("stalled") != std::string::npos;
  }));
  mode = ScriptedDriver::Mode::kHealthy;  // it recovers once the device answers again
  EXPECT_TRUE(eventually(
      [&] { return worker.snapshot(hal::monotonic_ns()).status == zeus::hal::HealthStatus::kOk; }));
}

TEST(DriverWorker, ThrowingDriverIsDeadWithItsErrorThenRetried) {
  std::atomic mode{ScriptedDriver::Mode::kThrow};
  DriverWorker worker(std::make_unique<ScriptedDriver>(mode), 1'000'000'000);
  worker.start();
  EXPECT_TRUE(eventually([&] {
    const auto h = worker.snapshot(hal::monotonic_ns());
    return h.status == zeus::hal::HealthStatus::kDead &&
           h.detail == "driver error: device unplugged";
  }));
  EXPECT_TRUE(eventually([&] { return worker.restarts() >= 2; }));
  mode = ScriptedDriver::Mode::kHealthy;
  EXPECT_TRUE(eventually(
      [&] { return worker.snapshot(hal::monotonic_ns()).status == zeus::hal::HealthStatus::kOk; },
      4000ms));
}

TEST(DriverWorker, StopAbandonsAHungDriverWithinGrace) {
  std::atomic mode{ScriptedDriver::Mode::kHang};
  auto worker = std::make_unique<DriverWorker>(std::make_unique<ScriptedDriver>(mode), 50'000'000);
  worker->start();
  std::this_thread::sleep_for(20ms);
  const auto begin = std::chrono::steady_clock::now();
  worker->stop(100ms);
  EXPECT_LT(std::chrono::steady_clock::now() - begin, 500ms);
  worker.reset();
  mode = ScriptedDriver::Mode::kHealthy;  // lets the abandoned thread finish on its own
  std::this_thread::sleep_for(20ms);
}

// A driver that last judged itself ok but whose newest sample is now older than 2 periods is
// stale at the snapshot, not only at its next poll.
class QuietDriver : public Driver {
 public:
  explicit QuietDriver(std::int64_t last_sample_ns, std::string detail = {})
      : last_sample_ns_(last_sample_ns), detail_(std::move(detail)) {}
  const std::string& name() const override { return name_; }
  void poll(std::chrono::milliseconds timeout) override { std::this_thread::sleep_for(timeout); }
  zeus::hal::DriverHealth health(std::int64_t) const override {
    zeus::hal::DriverHealth h;
    h.name = name_;
    h.expected_rate_hz = 10.0;
    h.last_sample_ns = last_sample_ns_;
    h.status = detail_.empty() ? zeus::hal::HealthStatus::kOk : zeus::hal::HealthStatus::kDegraded;
    h.detail = detail_;
    return h;
  }

 private:
  std::string name_ = "quiet";
  std::int64_t last_sample_ns_;
  std::string detail_;
};

TEST(DriverWorker, SnapshotJudgesTheSampleAgeAtTheTick) {
  const std::int64_t last = hal::monotonic_ns();
  DriverWorker worker(std::make_unique<QuietDriver>(last), 5'000'000'000);
  worker.start();
  ASSERT_TRUE(eventually(
      [&] { return worker.snapshot(last).status == zeus::hal::HealthStatus::kOk; }));  // polled
  EXPECT_EQ(worker.snapshot(last + 200'000'000).status, zeus::hal::HealthStatus::kOk);
  const auto stale = worker.snapshot(last + 200'000'001);  // just past 2 periods of 100 ms
  EXPECT_EQ(stale.status, zeus::hal::HealthStatus::kStale);
  EXPECT_NE(stale.detail.find("no sample for 200 ms"), std::string::npos) << stale.detail;
  worker.stop();
}

// A driver that saw only garbage keeps saying so once it is stale: the age alone would hide why.
TEST(DriverWorker, StaleKeepsTheDriversOwnDetail) {
  const std::int64_t last = hal::monotonic_ns();
  DriverWorker worker(std::make_unique<QuietDriver>(last, "12 bad checksums in 1 s"),
                      5'000'000'000);
  worker.start();
  ASSERT_TRUE(eventually([&] {
    return worker.snapshot(last).status == zeus::hal::HealthStatus::kDegraded;
  }));  // polled
  const auto stale = worker.snapshot(last + 300'000'000);
  EXPECT_EQ(stale.status, zeus::hal::HealthStatus::kStale);
  EXPECT_EQ(stale.detail, "no sample for 300 ms; 12 bad checksums in 1 s");
  worker.stop();
}

// The control loop passes its period as the horizon: a sample that will be over 2 periods old
// before the next tick is stale at this one, so the fault lands within 2 periods.
TEST(DriverWorker, StalenessIsJudgedOneTickAhead) {
  const std::int64_t last = hal::monotonic_ns();
  constexpr std::int64_t kTick = 10'000'000;
  DriverWorker worker(std::make_unique<QuietDriver>(last), 5'000'000'000);
  worker.start();
  ASSERT_TRUE(eventually(
      [&] { return worker.snapshot(last, kTick).status == zeus::hal::HealthStatus::kOk; }));
  EXPECT_EQ(worker.snapshot(last + 190'000'000, kTick).status, zeus::hal::HealthStatus::kOk);
  EXPECT_EQ(worker.snapshot(last + 190'000'001, kTick).status, zeus::hal::HealthStatus::kStale);
  worker.stop();
}

// Records the nice value its poll runs at.
class NiceProbe : public Driver {
 public:
  explicit NiceProbe(std::atomic<int>& seen) : seen_(seen) {}
  const std::string& name() const override { return name_; }
  void poll(std::chrono::milliseconds timeout) override {
    seen_ = ::getpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)));
    std::this_thread::sleep_for(timeout);
  }
  zeus::hal::DriverHealth health(std::int64_t) const override { return {}; }

 private:
  std::string name_ = "nice";
  std::atomic<int>& seen_;
};

TEST(DriverWorker, RunsBelowTheControlThreadsPriority) {
  const int base = ::getpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)));
  std::atomic<int> seen{-100};
  DriverWorker worker(std::make_unique<NiceProbe>(seen), 5'000'000'000, 5);
  worker.start();
  ASSERT_TRUE(eventually([&] { return seen.load() != -100; }));
  EXPECT_EQ(seen.load(), std::min(base + 5, 19));
  // The calling (control) thread keeps its own priority.
  EXPECT_EQ(::getpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid))), base);
  worker.stop();
}

}  // namespace
}  // namespace zeus::daemon
