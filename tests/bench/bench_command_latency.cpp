// Command latency end to end: client send -> the command's CAN frame on the bus.
//
// A real bench (zeus-vehicle-sim + zeusd on a private vbus and DDS domain, from the integration
// test support) and, in this process, a zeus_client commander and a passive vbus probe. Once
// engaged, the client alternates the steering command between two angles (a step small enough
// for zeusd's standstill rate limit, so one control step reaches it) at a jittered ~18 Hz; the
// latency of a command is from just before Client::send() to the first DBW_SteeringCmd frame
// carrying its angle (both CLOCK_REALTIME: the client's stamp and vbus's put-on-bus stamp).
//
// zeusd sends command frames on its 100 Hz tick, so this includes 0..10 ms of waiting for the
// next tick; the DDS hop alone is bench_dds_link's command one-way figure. The send times are
// jittered so they fall uniformly over the tick. With ZEUS_BENCH_SAMPLES_DIR set, every sample
// goes to DIR/command_e2e.txt ("send_s latency_us 0").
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

constexpr int kCommands = 200;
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

// Streams the current command at 50 Hz until engaged (zeusd engages only with a fresh one).
bool engage(zeus::client::Client& car, std::string& why) {
  const auto until = std::chrono::steady_clock::now() + 10s;
  bool armed = false;
  while (std::chrono::steady_clock::now() < until) {
    car.send(steer(0.0));
    std::this_thread::sleep_for(20ms);
    car.send(steer(0.0));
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
  }
  return false;
}

struct Sent {
  std::int64_t wall_ns;
  double steer_rad;
};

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
    std::mt19937 rng(5);  // fixed: the same schedule every run
    std::uniform_int_distribution<int> jitter_us(0, 10'000);
    std::vector<Sent> sent;
    const std::int64_t start_wall = zeus::interface::now_realtime_ns();
    auto next = std::chrono::steady_clock::now();
    for (int i = 0; i < kCommands; ++i) {
      const double rad = (i % 2 == 0) ? kStepRad : -kStepRad;
      sent.push_back({zeus::interface::now_realtime_ns(), rad});
      car.send(steer(rad));
      next += 50ms + std::chrono::microseconds(jitter_us(rng));
      std::this_thread::sleep_until(next);
    }
    std::this_thread::sleep_for(50ms);  // the last frame

    const auto frames = bench.probe().signal("DBW_SteeringCmd", "SteerAngleCmd", start_wall);
    std::vector<double> latency_us;
    std::ofstream samples;
    if (const char* dir = std::getenv("ZEUS_BENCH_SAMPLES_DIR"); dir != nullptr && *dir) {
      samples.open(std::string(dir) + "/command_e2e.txt");
    }
    std::size_t f = 0;
    for (std::size_t i = 0; i < sent.size(); ++i) {
      const std::int64_t until = i + 1 < sent.size() ? sent[i + 1].wall_ns : INT64_MAX;
      while (f < frames.size() && frames[f].stamp_ns < sent[i].wall_ns) ++f;
      for (std::size_t g = f; g < frames.size() && frames[g].stamp_ns < until; ++g) {
        if (std::abs(frames[g].value - sent[i].steer_rad) < kMatchRad) {
          const double us = static_cast<double>(frames[g].stamp_ns - sent[i].wall_ns) / 1e3;
          latency_us.push_back(us);
          if (samples) {
            samples << static_cast<double>(sent[i].wall_ns - start_wall) / 1e9 << ' ' << us
                    << " 0\n";
          }
          break;
        }
      }
    }
    state.SetIterationTime(percentile(latency_us, 0.5) / 1e6);
    state.counters["p50_us"] = percentile(latency_us, 0.5);
    state.counters["p99_us"] = percentile(latency_us, 0.99);
    state.counters["max_us"] = percentile(latency_us, 1.0);
    state.counters["sent"] = static_cast<double>(sent.size());
    state.counters["lost"] = static_cast<double>(sent.size() - latency_us.size());
    state.counters["frames"] = static_cast<double>(frames.size());
  }
  car.disengage();
}

BENCHMARK(BM_CommandToCanFrame)->Iterations(1)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
