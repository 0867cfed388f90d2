// Command latency end to end: client send -> the command's CAN frame on the bus.
//
// A real bench (zeus-vehicle-sim + zeusd on a private vbus and DDS domain, from the integration
// test support) and, in this process, a zeus_client commander and a passive vbus probe. Once
// engaged, the client alternates the steering command between two angles (a step small enough
// for zeusd's standstill rate limit, so one control step reaches it) at a jittered ~33 Hz; the
// latency of a command is from just before Client::send() to the first DBW_SteeringCmd frame
// carrying its angle (both CLOCK_REALTIME: the client's stamp and vbus's put-on-bus stamp).
//
// zeusd sends command frames on its 100 Hz tick, so this includes 0..10 ms of waiting for the
// next tick; the DDS hop alone is bench_dds_link's command one-way figure. The send times are
// jittered so they fall uniformly over the tick, which also measures the hop into the real
// zeusd: a command that takes d to reach zeusd's drain misses the first tick after its send
// with probability d / 10 ms, seen on the bus as a frame with the old angle sent after it
// (missed_ticks; transit_est_us = their fraction x 10 ms, +-1 miss = +-25 us at 400 commands).
// With ZEUS_BENCH_SAMPLES_DIR set, every sample goes to DIR/command_e2e.txt
// ("send_s latency_us 0").
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "support/bench.hpp"
#include "zeus/client/client.hpp"
#include "zeus/interface/time.hpp"

namespace {

using namespace std::chrono_literals;

constexpr int kCommands = 400;
constexpr double kTickUs = 10'000;     // zeusd's control period (100 Hz)
constexpr double kStepRad = 0.0025;    // +-: 5 mrad per change, under 0.6 rad/s * 10 ms
constexpr double kMatchRad = 0.00005;  // half the DBC resolution (0.0001 rad)

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

zeus::client::Command steer(double rad) {
  zeus::client::Command c;
  c.steer_rad = rad;
  c.brake_fraction = 0.6;  // standing still, brake held: steering is all that moves
  return c;
}

// Streams the current command at 50 Hz until engaged (zeusd engages only with a fresh one);
// after a load-spike FAULT (feedback lagged) it resets first, as an operator would.
bool engage(zeus::client::Client& car, std::string& why) {
  const auto until = std::chrono::steady_clock::now() + 10s;
  bool armed = false;
  while (std::chrono::steady_clock::now() < until) {
    car.send(steer(0.0));
    std::this_thread::sleep_for(20ms);
    car.send(steer(0.0));
    if (const auto status = car.status(); status && status->state == "FAULT") {
      const auto reply = car.reset();
      why = "reset: " + reply.reason;
      continue;
    }
    if (!armed) {
      const auto reply = car.arm();
      armed = reply.accepted;
      why = "arm: " + reply.reason;
      continue;
    }
    car.send(steer(0.0));
    const auto reply = car.engage();
    if (reply.accepted) return true;
    why = "engage: " + reply.reason;
    armed = reply.state == "ARMED";
  }
  return false;
}

struct Sent {
  std::int64_t wall_ns;
  double steer_rad;
};

struct Run {
  std::vector<double> latency_us;
  int missed_ticks = 0;
  std::size_t frames = 0;
};

// Sends kCommands alternating angles; each one's latency is to the first frame that changes
// to its angle (a frame already at that angle, e.g. after a safe stop, is no match).
Run measure(zeus::client::Client& car, zeus::itest::Bench& bench) {
  std::mt19937 rng(5);  // fixed: the same schedule every run
  std::uniform_int_distribution<int> jitter_us(0, 10'000);
  std::vector<Sent> sent;
  const std::int64_t start_wall = zeus::interface::now_realtime_ns();
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < kCommands; ++i) {
    const double rad = (i % 2 == 0) ? kStepRad : -kStepRad;
    sent.push_back({zeus::interface::now_realtime_ns(), rad});
    car.send(steer(rad));
    next += 25ms + std::chrono::microseconds(jitter_us(rng));
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(50ms);  // the last frame

  const auto frames = bench.probe().signal("DBW_SteeringCmd", "SteerAngleCmd", start_wall);
  Run run;
  run.frames = frames.size();
  std::ofstream samples;
  if (const char* dir = std::getenv("ZEUS_BENCH_SAMPLES_DIR"); dir != nullptr && *dir) {
    samples.open(std::string(dir) + "/command_e2e.txt");
  }
  const auto at = [](const auto& frame, double rad) {
    return std::abs(frame.value - rad) < kMatchRad;
  };
  std::size_t f = 0;
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const std::int64_t until = i + 1 < sent.size() ? sent[i + 1].wall_ns : INT64_MAX;
    while (f < frames.size() && frames[f].stamp_ns < sent[i].wall_ns) ++f;
    for (std::size_t g = f; g < frames.size() && frames[g].stamp_ns < until; ++g) {
      if (!at(frames[g], sent[i].steer_rad)) continue;
      if (g == 0 || at(frames[g - 1], sent[i].steer_rad)) break;  // not a change: no match
      const double us = static_cast<double>(frames[g].stamp_ns - sent[i].wall_ns) / 1e3;
      run.latency_us.push_back(us);
      if (frames[g - 1].stamp_ns > sent[i].wall_ns) ++run.missed_ticks;
      if (samples) {
        samples << static_cast<double>(sent[i].wall_ns - start_wall) / 1e9 << ' ' << us << " 0\n";
      }
      break;
    }
  }
  return run;
}

void BM_CommandToCanFrame(benchmark::State& state) {
  const std::string missing = zeus::itest::Bench::missing_binaries();
  if (!missing.empty()) {
    state.SkipWithError(("not built: " + missing).c_str());
    return;
  }
  zeus::itest::Bench bench("bench_command_latency");
  zeus::client::ClientConfig config;
  config.name = "bench-latency";
  config.dds.domain_id = bench.domain();
  zeus::client::Client car(config);
  if (!car.wait_for_daemon(10s)) {
    state.SkipWithError("zeusd not matched on DDS");
    return;
  }
  std::string why;
  if (!engage(car, why)) {
    state.SkipWithError(("not engaged: " + why).c_str());
    return;
  }

  for (auto _ : state) {
    // A load spike can starve the client past the command timeout; zeusd then safe-stops and
    // the run measures nothing. Re-engage and run again (at most twice more).
    Run run;
    int attempts = 0;
    while (true) {
      ++attempts;
      run = measure(car, bench);
      const auto status = car.status();
      if (status && status->state == "ENGAGED") break;
      if (attempts == 3 || !engage(car, why)) {
        state.SkipWithError(("dropped out of ENGAGED in every run (machine too loaded?); last: " +
                             (status ? status->state : std::string("no status")) + ", " + why)
                                .c_str());
        return;
      }
    }
    const auto& latency_us = run.latency_us;
    state.SetIterationTime(percentile(latency_us, 0.5) / 1e6);
    state.counters["p50_us"] = percentile(latency_us, 0.5);
    state.counters["p99_us"] = percentile(latency_us, 0.99);
    state.counters["max_us"] = percentile(latency_us, 1.0);
    state.counters["sent"] = kCommands;
    // Not on the bus before the next command replaced it (zeusd only ever sends the newest).
    state.counters["superseded"] = static_cast<double>(kCommands - latency_us.size());
    state.counters["frames"] = static_cast<double>(run.frames);
    state.counters["attempts"] = attempts;
    state.counters["missed_ticks"] = run.missed_ticks;
    state.counters["transit_est_us"] =
        latency_us.empty() ? -1.0
                           : kTickUs * run.missed_ticks / static_cast<double>(latency_us.size());
  }
  car.disengage();
}

BENCHMARK(BM_CommandToCanFrame)->Iterations(1)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
