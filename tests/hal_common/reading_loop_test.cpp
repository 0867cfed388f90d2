// The reading loop on a real thread, with a scripted device: opens that fail, reads that throw,
// go silent, end, block; callbacks that throw; device counts that make health degraded.
#include "zeus/hal/reading_loop.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>

namespace zeus::hal {
namespace {

using namespace std::chrono_literals;
using Loop = ReadingLoop<int>;

// What the scripted device does; the test and the reading thread share it.
struct Script {
  std::atomic<int> failing_opens{0};
  std::atomic<int> opens{0}, closes{0};
  // One read step; `n` counts the reads since the thread started.
  std::function<ReadStep(Loop::Context&, int n)> read;
  std::atomic<int> reads{0};
  std::atomic<bool> reader_gone{false};  // the reading thread has let go of its reader
};

class ScriptedReader final : public Loop::Reader {
 public:
  explicit ScriptedReader(std::shared_ptr<Script> script) : script_(std::move(script)) {}
  ~ScriptedReader() override { script_->reader_gone = true; }
  void open(Loop::Context&) override {
    if (script_->failing_opens > 0) {
      --script_->failing_opens;
      throw std::runtime_error("device absent");
    }
    ++script_->opens;
  }
  ReadStep read(Loop::Context& loop) override { return script_->read(loop, script_->reads++); }
  void close() override { ++script_->closes; }

 private:
  std::shared_ptr<Script> script_;
};

ReadingLoopConfig config_for_test() {
  ReadingLoopConfig c;
  c.name = "test";
  c.expected_rate_hz = 20.0;  // stale 100 ms after a sample; the scripts deliver every ~10 ms
  c.queue_depth = 4;
  c.reopen_backoff_ms = 40;
  c.hung_after_ms = 300;
  c.thread = "test thread";
  c.sample = "thing";
  return c;
}

Loop::ReaderFactory factory(const std::shared_ptr<Script>& script) {
  return [script](Loop::Context&) { return std::make_unique<ScriptedReader>(script); };
}

bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds limit = 3s) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return done();
}

// Delivers one sample every 10 ms of the real clock.
ReadStep steady_samples(Loop::Context& loop, int n) {
  std::this_thread::sleep_for(10ms);
  loop.deliver(int{n}, loop.now());
  return ReadStep::kContinue;
}

TEST(ReadingLoop, FailedOpensAreCountedAndRetriedUntilTheDeviceComes) {
  auto script = std::make_shared<Script>();
  script->failing_opens = 3;
  script->read = steady_samples;
  Loop loop(config_for_test(), factory(script));
  EXPECT_EQ(loop.health().status, HealthStatus::kDead);  // not started
  loop.start();
  ASSERT_TRUE(wait_until([&] { return loop.health().samples >= 3; }));
  const DriverHealth h = loop.health();
  EXPECT_EQ(h.errors, 3u);
  EXPECT_EQ(h.detail, "device absent");
  EXPECT_EQ(script->opens, 1);
  EXPECT_EQ(loop.reopens(), 0u);  // a failed open is not a reopen
  const auto first = loop.pop(1s);
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(*first, 0);
  loop.stop();
  EXPECT_EQ(loop.health().status, HealthStatus::kDead);
}

TEST(ReadingLoop, HealthIsOkAtTheRateAndStaleWhenSamplesStop) {
  auto script = std::make_shared<Script>();
  script->read = steady_samples;
  Loop loop(config_for_test(), factory(script));
  loop.start();
  ASSERT_TRUE(wait_until([&] { return loop.health().samples >= 5; }));
  const DriverHealth h = loop.health();
  EXPECT_NE(h.status, HealthStatus::kDead);
  EXPECT_NE(h.status, HealthStatus::kStale);
  EXPECT_EQ(h.name, "test");
  // Timing alone decides staleness: 2x the 50 ms period after the newest sample.
  EXPECT_NE(loop.health(h.last_sample_ns + 90'000'000).status, HealthStatus::kStale);
  EXPECT_EQ(loop.health(h.last_sample_ns + 101'000'000).status, HealthStatus::kStale);
  // The rate window counts the last second only.
  EXPECT_EQ(loop.health(h.last_sample_ns + 1'500'000'000).measured_rate_hz, 0.0);
  loop.stop();
}

TEST(ReadingLoop, AThrowingReadIsCountedAndTheDeviceReopenedAfterTheBackoff) {
  auto script = std::make_shared<Script>();
  script->read = [](Loop::Context& loop, int n) {
    if (n == 2) throw std::runtime_error("cable pulled");
    return steady_samples(loop, n);
  };
  Loop loop(config_for_test(), factory(script));
  loop.start();
  ASSERT_TRUE(wait_until([&] { return script->opens >= 2 && loop.health().samples >= 4; }));
  const DriverHealth h = loop.health();
  EXPECT_EQ(h.errors, 1u);
  EXPECT_EQ(h.detail, "cable pulled");
  EXPECT_EQ(loop.reopens(), 1u);
  EXPECT_EQ(script->closes, 1);
  loop.stop();
}

TEST(ReadingLoop, ReopenIsImmediateAndRetryWaitsTheBackoff) {
  for (const ReadStep step : {ReadStep::kReopen, ReadStep::kRetry}) {
    auto script = std::make_shared<Script>();
    std::atomic<std::int64_t> asked_ns{0}, reopened_ns{0};
    script->read = [&, step](Loop::Context& loop, int n) {
      if (n == 0) {
        asked_ns = loop.now();
        return step;
      }
      if (n == 1) reopened_ns = loop.now();
      return steady_samples(loop, n);
    };
    ReadingLoopConfig config = config_for_test();
    config.reopen_backoff_ms = 300;
    Loop loop(config, factory(script));
    loop.start();
    ASSERT_TRUE(wait_until([&] { return reopened_ns.load() != 0; }));
    loop.stop();
    const std::int64_t gap_ms = (reopened_ns - asked_ns) / 1'000'000;
    EXPECT_EQ(script->opens, 2);
    EXPECT_EQ(loop.reopens(), 1u);
    EXPECT_EQ(loop.health().errors, 0u);  // asking for a reopen is no error by itself
    if (step == ReadStep::kReopen) {
      EXPECT_LT(gap_ms, 200);
    } else {
      EXPECT_GE(gap_ms, 300);
    }
  }
}

TEST(ReadingLoop, AFinishedSourceEndsTheThreadAndWakesTheConsumer) {
  auto script = std::make_shared<Script>();
  script->read = [](Loop::Context& loop, int n) {
    if (n == 3) return ReadStep::kFinished;
    loop.deliver(int{n}, loop.now());
    return ReadStep::kContinue;
  };
  Loop loop(config_for_test(), factory(script));
  loop.start();
  ASSERT_TRUE(wait_until([&] { return loop.finished(); }));
  for (int i = 0; i < 3; ++i) EXPECT_NE(loop.pop(), nullptr);
  const auto before = std::chrono::steady_clock::now();
  EXPECT_EQ(loop.pop(5s), nullptr);  // returns at once: nothing more will come
  EXPECT_LT(std::chrono::steady_clock::now() - before, 1s);
  ASSERT_TRUE(wait_until([&] { return loop.health().status == HealthStatus::kDead; }));
  EXPECT_EQ(loop.health().detail, "replay finished");
  EXPECT_EQ(loop.health().samples, 3u);
}

TEST(ReadingLoop, AThrowingCallbackIsCountedAndTheLoopGoesOn) {
  auto script = std::make_shared<Script>();
  script->read = steady_samples;
  Loop loop(config_for_test(), factory(script),
            [](const Loop::SamplePtr&) { throw std::runtime_error("consumer bug"); });
  loop.start();
  ASSERT_TRUE(wait_until([&] { return loop.health().samples >= 3; }));
  const DriverHealth h = loop.health();
  EXPECT_GE(h.errors, 2u);
  EXPECT_EQ(h.detail.substr(0, 26), "thing callback threw: cons");
  loop.stop();
}

TEST(ReadingLoop, DeviceCountsAndQueueDropsAreInHealth) {
  auto script = std::make_shared<Script>();
  script->read = [](Loop::Context& loop, int n) {
    std::this_thread::sleep_for(10ms);
    loop.set_device_counts(7, 11);
    loop.deliver(int{n}, loop.now());
    return ReadStep::kContinue;
  };
  ReadingLoopConfig config = config_for_test();
  config.queue_depth = 1;  // the consumer never pops: every push after the first drops one
  Loop loop(config, factory(script));
  loop.start();
  ASSERT_TRUE(wait_until([&] { return loop.health().samples >= 5; }));
  loop.stop();
  const DriverHealth h = loop.health();
  EXPECT_EQ(h.errors, 7u);
  EXPECT_EQ(h.drops, 11u + h.samples - 1);
}

TEST(ReadingLoop, LossInTheWindowDegradesARunningLoop) {
  auto script = std::make_shared<Script>();
  std::atomic<bool> lossy{true};
  script->read = [&](Loop::Context& loop, int n) {
    std::this_thread::sleep_for(10ms);
    loop.deliver(int{n}, loop.now(), lossy ? 1 : 0);
    return ReadStep::kContinue;
  };
  Loop loop(config_for_test(), factory(script));
  loop.start();
  ASSERT_TRUE(wait_until([&] { return loop.health().samples >= 3; }));
  EXPECT_EQ(loop.health().status, HealthStatus::kDegraded);
  lossy = false;
  // Once the lossy samples leave the one-second window, the loop is healthy again.
  ASSERT_TRUE(wait_until([&] { return loop.health().status == HealthStatus::kOk; }, 3s));
  loop.stop();
}

TEST(ReadingLoop, ABlockedReadIsDeadAndStopDetachesIt) {
  auto script = std::make_shared<Script>();
  auto release = std::make_shared<std::atomic<bool>>(false);
  script->read = [release](Loop::Context& loop, int n) {
    if (n == 1) {
      while (!*release) std::this_thread::sleep_for(5ms);  // a device read that never returns
    }
    loop.deliver(int{n}, loop.now());
    return ReadStep::kContinue;
  };
  Loop loop(config_for_test(), factory(script));
  loop.start();
  ASSERT_TRUE(wait_until([&] { return script->reads >= 2; }));
  ASSERT_TRUE(wait_until([&] { return loop.health().status == HealthStatus::kDead; }, 2s));
  EXPECT_EQ(loop.health().detail, "test thread unresponsive (blocked in a read)");
  const auto before = std::chrono::steady_clock::now();
  loop.stop(100ms);
  EXPECT_LT(std::chrono::steady_clock::now() - before, 1s);
  EXPECT_EQ(loop.health().detail, "test thread did not stop within 100 ms; detached");
  *release = true;  // the detached thread finishes on state it shares
  EXPECT_TRUE(wait_until([&] { return script->reader_gone.load(); }));
}

TEST(ReadingLoop, AFailingReaderFactoryStopsTheThreadWithItsReason) {
  Loop loop(config_for_test(), [](Loop::Context&) -> std::unique_ptr<Loop::Reader> {
    throw std::runtime_error("bad calibration");
  });
  loop.start();
  ASSERT_TRUE(wait_until([&] { return loop.health().detail.find("bad") != std::string::npos; }));
  EXPECT_EQ(loop.health().detail, "test thread stopped: bad calibration");
  EXPECT_EQ(loop.health().status, HealthStatus::kDead);
}

TEST(ReadingLoop, ATimeSourceCanBeGiven) {
  std::atomic<std::int64_t> fake_ns{5'000'000'000};
  ReadingLoopConfig config = config_for_test();
  config.monotonic_ns = [&] { return fake_ns.load(); };
  auto script = std::make_shared<Script>();
  script->read = [](Loop::Context& loop, int n) {
    if (n == 0) loop.deliver(int{n}, loop.now());
    std::this_thread::sleep_for(5ms);
    return ReadStep::kContinue;
  };
  Loop loop(config, factory(script));
  loop.start();
  ASSERT_TRUE(wait_until([&] { return loop.health().samples == 1; }));
  EXPECT_EQ(loop.health().last_sample_ns, 5'000'000'000);
  EXPECT_EQ(loop.now(), 5'000'000'000);
  loop.stop();
}

}  // namespace
}  // namespace zeus::hal
