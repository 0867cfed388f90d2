// bench_safety: the cost of one safety-core step() (one 10 ms control period: a command, three
// feedback frames, a report, two encoded command frames through the whitelist) in steady
// engaged driving, in a safe stop and in standby, against a baseline in the same run: a plain
// clamp of the same command to static bounds (what a core without state, rates, watchdogs and
// RX checks would cost). Also runs the random-stream property check at 10^6 streams
// (ZEUS_SAFETY_PROPERTY_STREAMS overrides) and the safe-stop dominance check at 10^6 stops
// (ZEUS_SAFETY_SAFE_STOP_STREAMS overrides), reported per second.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "property_streams.hpp"
#include "rig.hpp"
#include "safe_stop_streams.hpp"

namespace zeus::safety::test {
namespace {

// A core stepping at 100 Hz with fresh feedback and (optionally) a fresh command every step.
class Loop {
 public:
  explicit Loop(double speed_mps) : config_(make_config(&encoder_)) {
    report_.speed_mps = speed_mps;
    report_.gear = Gear::kDrive;
  }

  const StepResult& step_once(bool with_command, const Request* request = nullptr) {
    now_ += kPeriod;
    ++k_;
    for (std::uint32_t i = 0; i < events_.size(); ++i) events_[i] = {i, now_, counter_, true};
    counter_ = (counter_ + 1) % 16;
    report_.stamp_ns = now_;
    report_.dbw_enabled = result_.state.last_sent.enable;  // the ECU follows (cross-checked)
    Inputs in;
    if (with_command) {
      Command c;
      c.stamp_ns = now_;
      c.steer_angle_rad = 0.05 * std::sin(static_cast<double>(k_) * 0.01);  // gentle weave
      c.accel_mps2 = 0.5 * std::sin(static_cast<double>(k_) * 0.003);
      in.command = c;
    }
    if (request != nullptr) in.requests = {request, 1};
    in.report = report_;
    in.rx_events = events_;
    result_ = step(config_, result_.state, in, now_);
    return result_;
  }

  Mode mode() const { return result_.state.mode; }

 private:
  TestEncoder encoder_;
  Config config_;
  VehicleReport report_;
  StepResult result_{};
  std::array<RxEvent, 3> events_{};
  TimeNs now_ = kSecond;
  std::uint32_t counter_ = 0;
  std::uint64_t k_ = 0;
};

Loop engaged_loop() {
  Loop loop(15.0);
  const Request arm = Request::kArm;
  const Request engage = Request::kEngage;
  loop.step_once(true);
  loop.step_once(true, &arm);
  loop.step_once(true, &engage);
  return loop;
}

void BM_StepEngaged(benchmark::State& state) {
  Loop loop = engaged_loop();
  for (auto _ : state) benchmark::DoNotOptimize(loop.step_once(true));
  if (loop.mode() != Mode::kEngaged) state.SkipWithError("left ENGAGED");
}
BENCHMARK(BM_StepEngaged);

void BM_StepSafeStop(benchmark::State& state) {
  Loop loop = engaged_loop();
  const Request disengage = Request::kDisengage;
  loop.step_once(true, &disengage);
  // Speed is held at 15 m/s, so the stop never completes: every step is a ramp/hold step.
  for (auto _ : state) benchmark::DoNotOptimize(loop.step_once(false));
  if (loop.mode() != Mode::kSafeStop) state.SkipWithError("left SAFE_STOP");
}
BENCHMARK(BM_StepSafeStop);

void BM_StepStandby(benchmark::State& state) {
  Loop loop(0.0);
  for (auto _ : state) benchmark::DoNotOptimize(loop.step_once(true));
}
BENCHMARK(BM_StepStandby);

// Baseline: clamp the same command to static bounds and nothing else.
void BM_BaselinePlainClamp(benchmark::State& state) {
  const Limits limits;
  std::uint64_t k = 0;
  for (auto _ : state) {
    ++k;
    const double steer = 0.05 * std::sin(static_cast<double>(k) * 0.01);
    const double accel = 0.5 * std::sin(static_cast<double>(k) * 0.003);
    Actuation a;
    a.enable = true;
    a.steer_angle_rad = std::clamp(steer, -limits.steer_angle_max_rad, limits.steer_angle_max_rad);
    a.accel_mps2 = std::clamp(accel, limits.accel_min_mps2, limits.accel_max_mps2);
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_BaselinePlainClamp);

void BM_PropertyStreams(benchmark::State& state) {
  const long streams = property_streams_from_env(1000000);
  PropertySummary summary;
  for (auto _ : state) summary = run_property_streams(streams);
  if (summary.failures != 0) state.SkipWithError(summary.first_failure.c_str());
  state.counters["streams"] = static_cast<double>(summary.streams);
  state.counters["steps"] = static_cast<double>(summary.steps);
  state.counters["streams_per_s"] =
      benchmark::Counter(static_cast<double>(summary.streams), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PropertyStreams)->Iterations(1)->Unit(benchmark::kSecond);  // rate per CPU second

void BM_SafeStopDominance(benchmark::State& state) {
  const long stops = safe_stop_streams_from_env(1000000);
  SafeStopSummary summary;
  for (auto _ : state) summary = run_safe_stop_streams(stops);
  if (summary.failures != 0) state.SkipWithError(summary.first_failure.c_str());
  state.counters["stops"] = static_cast<double>(summary.stops);
  state.counters["steps"] = static_cast<double>(summary.steps);
  state.counters["stops_per_s"] =
      benchmark::Counter(static_cast<double>(summary.stops), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SafeStopDominance)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace zeus::safety::test

BENCHMARK_MAIN();
