// Command latency end to end: client send -> the command's CAN frame on the bus.
//
// A real bench (zeus-vehicle-sim + zeusd on a private vbus and DDS domain, from the integration
// test support) and, in this process, a zeus_client commander and a passive vbus probe. Once
// engaged, the client alternates the steering command between two angles 5 mrad apart; the
// latency of a command is from just before Client::send() to the first DBW_SteeringCmd frame
// carrying its angle (both CLOCK_REALTIME: the client's stamp and vbus's put-on-bus stamp).
//
// zeus_dbw sends on command (docs/zeusd.md, "When frames go out"): zeusd steps as soon as a
// fresh command arrives. Two clients:
//   Steady     100 Hz on an absolute schedule, as a controller runs: zeusd locks to it and
//              every command is stepped on arrival, a full period after the previous one, so
//              the 5 mrad step is inside the standstill rate limit (0.6 rad/s x 10 ms).
//   Irregular  ~33 Hz, jittered so sends fall anywhere in zeusd's period: a command may arrive
//              just after a periodic step; it is stepped at once, but the rate limit over that
//              short interval allows only part of the 5 mrad (0.6 rad/s x the time since that
//              step), so the frame carrying all of it is the next one. The latency is to the
//              first frame moved toward the command by at least one DBC step (0.1 mrad, which
//              needs ~0.1 ms since the previous step); full_p50/p99 is to the frame carrying all
//              of it: that is the rate limit at work, not transport.
// With ZEUS_BENCH_SAMPLES_DIR set, every sample goes to DIR/command_e2e_<client>.txt
// ("send_s latency_us 0").
#include <benchmark/benchmark.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "support/bench.hpp"
#include "zeus/client/client.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/interface/keys.hpp"
#include "zeus/interface/time.hpp"

namespace {

using namespace std::chrono_literals;

constexpr int kCommands = 400;  // ZEUS_BENCH_COUNT_SCALE (0..1] runs a fraction (min 50)

int command_count() {
  const char* scale = std::getenv("ZEUS_BENCH_COUNT_SCALE");
  const double f = scale != nullptr ? std::clamp(std::atof(scale), 0.01, 1.0) : 1.0;
  return std::max(50, static_cast<int>(kCommands * f));
}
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
    if (const auto status = car.status(); status && status->mode == zeus::client::Mode::kFault) {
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
    armed = reply.mode == zeus::client::Mode::kArmed;
  }
  return false;
}

struct Sent {
  std::int64_t wall_ns;
  double steer_rad;
};

struct Run {
  std::vector<double> latency_us;       // to the first frame moved toward the command
  std::vector<double> full_latency_us;  // to the first frame carrying all of it
  std::size_t frames = 0;
  double seconds = 0;
};

enum class Pattern { kSteady, kIrregular };

// Sends command_count() alternating angles; each one's latency is to the first frame that changes
// to its angle (a frame already at that angle, e.g. after a safe stop, is no match).
Run measure(zeus::client::Client& car, zeus::itest::Bench& bench, Pattern pattern,
            const std::string& samples_name) {
  std::mt19937 rng(5);  // fixed: the same schedule every run
  std::uniform_int_distribution<int> jitter_us(0, 10'000);
  const auto interval = [&] {
    return pattern == Pattern::kSteady
               ? std::chrono::microseconds(10'000)
               : std::chrono::microseconds(25'000) + std::chrono::microseconds(jitter_us(rng));
  };
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < 50; ++i) {  // lead-in at the same cadence, not measured
    car.send(steer(0.0));
    next += interval();
    std::this_thread::sleep_until(next);
  }
  std::vector<Sent> sent;
  const std::int64_t start_wall = zeus::hal::realtime_ns();
  const int count = command_count();
  for (int i = 0; i < count; ++i) {
    const double rad = (i % 2 == 0) ? kStepRad : -kStepRad;
    sent.push_back({zeus::hal::realtime_ns(), rad});
    car.send(steer(rad));
    next += interval();
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(50ms);  // the last frame

  const auto frames = bench.probe().signal("DBW_SteeringCmd", "SteerAngleCmd", start_wall);
  Run run;
  run.frames = frames.size();
  run.seconds = static_cast<double>(zeus::hal::realtime_ns() - start_wall) / 1e9;
  std::ofstream samples;
  if (const char* dir = std::getenv("ZEUS_BENCH_SAMPLES_DIR"); dir != nullptr && *dir) {
    samples.open(std::string(dir) + "/" + samples_name + ".txt");
  }
  const auto at = [](const auto& frame, double rad) {
    return std::abs(frame.value - rad) < kMatchRad;
  };
  const auto us_after = [](const auto& frame, const Sent& s) {
    return static_cast<double>(frame.stamp_ns - s.wall_ns) / 1e3;
  };
  std::size_t f = 0;
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const Sent& s = sent[i];
    const std::int64_t until = i + 1 < sent.size() ? sent[i + 1].wall_ns : INT64_MAX;
    while (f < frames.size() && frames[f].stamp_ns < s.wall_ns) ++f;
    if (f == 0 || f >= frames.size() || at(frames[f - 1], s.steer_rad)) continue;  // no change
    // Before the send the frames hold the previous angle; the first one moved toward this
    // command by at least one DBC step is its effect reaching the bus (the rate limit may
    // spread the rest over the next steps).
    const double before = frames[f - 1].value;
    const double toward = s.steer_rad > before ? 1.0 : -1.0;
    bool moved = false;
    for (std::size_t g = f; g < frames.size() && frames[g].stamp_ns < until; ++g) {
      if (!moved && (frames[g].value - before) * toward > kMatchRad) {
        moved = true;
        run.latency_us.push_back(us_after(frames[g], s));
        if (samples) {
          samples << static_cast<double>(s.wall_ns - start_wall) / 1e9 << ' '
                  << run.latency_us.back() << " 0\n";
        }
      }
      if (at(frames[g], s.steer_rad)) {
        run.full_latency_us.push_back(us_after(frames[g], s));
        break;
      }
    }
  }
  return run;
}

// Secured: zeusd and the client hold identities made for the run (commands encrypted and
// access-controlled, sensors signed: the shipped default), in a directory of their own that is
// removed however the run ends: on return, on an exception (reported as the benchmark's
// error), and on SIGINT, SIGTERM or SIGHUP, whose handler removes exactly the files made, with
// unlink(2) and rmdir(2) only (async-signal-safe), before the signal ends the process.
class RunKeys {
 public:
  explicit RunKeys(std::filesystem::path dir) : dir_(std::move(dir)) {
    namespace keys = zeus::interface::keys;
    std::filesystem::remove_all(dir_);
    try {
      keys::init(dir_);
      keys::IssueOptions zeusd_role, commander_role;
      zeusd_role.role = keys::Role::kZeusd;
      commander_role.role = keys::Role::kCommander;
      zeusd = keys::issue(dir_, "car", zeusd_role);
      client = keys::issue(dir_, "bench", commander_role);
      list_for_signals();
    } catch (...) {
      remove();
      throw;
    }
  }
  ~RunKeys() { remove(); }
  RunKeys(const RunKeys&) = delete;
  RunKeys& operator=(const RunKeys&) = delete;

  std::filesystem::path zeusd, client;

 private:
  void remove() {
    listed_ = nullptr;
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  // Files first, then directories deepest first: the order the handler removes them in.
  void list_for_signals() {
    std::vector<std::string> dirs{dir_.string()};
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir_))
      (entry.is_directory() ? dirs : paths_).push_back(entry.path().string());
    std::sort(dirs.begin(), dirs.end(),
              [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
    files_ = paths_.size();
    paths_.insert(paths_.end(), dirs.begin(), dirs.end());
    for (const auto& p : paths_) c_paths_.push_back(p.c_str());
    c_paths_.push_back(nullptr);
    struct sigaction action {};
    action.sa_handler = on_signal;
    for (const int signo : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(signo, &action, nullptr);
    listed_ = c_paths_.data();
  }
  static void on_signal(int signo) {
    if (const char* const* paths = listed_; paths != nullptr)
      for (std::size_t i = 0; paths[i] != nullptr; ++i)
        (void)(i < files_ ? ::unlink(paths[i]) : ::rmdir(paths[i]));
    ::signal(signo, SIG_DFL);
    ::raise(signo);
  }

  std::filesystem::path dir_;
  std::vector<std::string> paths_;
  std::vector<const char*> c_paths_;
  static inline const char* const* volatile listed_ = nullptr;  // what the handler removes
  static inline std::size_t files_ = 0;                         // the first files_ are files
};

void command_to_can_frame(benchmark::State& state, Pattern pattern, const std::string& name,
                          bool secured = false);

// Any failure is the benchmark's error, so the key set's destructor always runs (an exception
// leaving a benchmark ends the process without unwinding).
void command_to_can_frame_or_error(benchmark::State& state, Pattern pattern,
                                   const std::string& name, bool secured = false) {
  try {
    command_to_can_frame(state, pattern, name, secured);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

void command_to_can_frame(benchmark::State& state, Pattern pattern, const std::string& name,
                          bool secured) {
  const std::string missing = zeus::itest::Bench::missing_binaries();
  if (!missing.empty()) {
    state.SkipWithError(("not built: " + missing).c_str());
    return;
  }
  zeus::itest::BenchOptions options;
  std::optional<RunKeys> keys;
  if (secured) {
    keys.emplace(std::filesystem::temp_directory_path() /
                 ("zeus-bench-keys-" + std::to_string(::getpid())));
    options.identity = keys->zeusd;
  }
  zeus::itest::Bench bench("bench_command_latency", options);
  zeus::client::ClientConfig config;
  config.name = "bench-latency";
  config.dds.domain_id = bench.domain();
  if (keys) config.dds.identity = keys->client.string();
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
      run = measure(car, bench, pattern, name);
      const auto status = car.status();
      if (status && status->mode == zeus::client::Mode::kEngaged) break;
      if (attempts == 3 || !engage(car, why)) {
        state.SkipWithError(("dropped out of ENGAGED in every run (machine too loaded?); last: " +
                             (status ? std::string(zeus::safety::to_string(status->mode))
                                     : std::string("no status")) +
                             ", " + why)
                                .c_str());
        return;
      }
    }
    const auto& latency_us = run.latency_us;
    state.SetIterationTime(percentile(latency_us, 0.5) / 1e6);
    state.counters["p50_us"] = percentile(latency_us, 0.5);
    state.counters["p99_us"] = percentile(latency_us, 0.99);
    state.counters["max_us"] = percentile(latency_us, 1.0);
    state.counters["full_p50_us"] = percentile(run.full_latency_us, 0.5);
    state.counters["full_p99_us"] = percentile(run.full_latency_us, 0.99);
    state.counters["sent"] = command_count();
    // Not on the bus before the next command replaced it (zeusd only ever sends the newest).
    state.counters["superseded"] =
        static_cast<double>(command_count()) - static_cast<double>(latency_us.size());
    state.counters["frames"] = static_cast<double>(run.frames);
    state.counters["attempts"] = attempts;
    // What the bus sees: stepping on command must not push the frame rate much past 100 Hz.
    state.counters["frame_rate_hz"] = static_cast<double>(run.frames) / run.seconds;
  }
  car.disengage();
}

void BM_CommandToCanFrameSteady(benchmark::State& state) {
  command_to_can_frame_or_error(state, Pattern::kSteady, "command_e2e_steady");
}
void BM_CommandToCanFrameIrregular(benchmark::State& state) {
  command_to_can_frame_or_error(state, Pattern::kIrregular, "command_e2e_irregular");
}
// The same steady client on a secured link (docs/security.md).
void BM_CommandToCanFrameSteadySecured(benchmark::State& state) {
  command_to_can_frame_or_error(state, Pattern::kSteady, "command_e2e_steady_secured", true);
}

BENCHMARK(BM_CommandToCanFrameSteady)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CommandToCanFrameIrregular)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CommandToCanFrameSteadySecured)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
