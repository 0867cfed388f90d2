// Cost of the vehicle profile layer per 10 ms control cycle, for each shipped profile:
// encoding the command frames due in a cycle, decoding the feedback frames that arrive in it,
// and both together. Baseline in the same run: the same command frames built through the
// generic name-based dbc::encode_frame (what a profile-less daemon would do).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "zeus/dbc/codec.hpp"
#include "zeus/vehicle/ecu.hpp"
#include "zeus/vehicle_adapter/decoder.hpp"
#include "zeus/vehicle_adapter/encoder.hpp"
#include "zeus/vehicle_adapter/profile.hpp"

namespace {

using namespace zeus;
constexpr safety::TimeNs kPeriod = 10'000'000;
constexpr std::uint64_t kCycles = 100;  // one second of traffic, replayed

struct Fixture {
  vehicle_adapter::SafetyProfile profile;
  std::unique_ptr<vehicle_adapter::ProfileEncoder> encoder;
  std::vector<std::vector<dbc::CanFrame>> feedback;  // per cycle: the reports arriving
};

std::unique_ptr<Fixture> make_fixture(const std::string& name) {
  vehicle::LoadOptions options;
  if (name == "gm_global_a") {
    const auto dbc =
        std::filesystem::path(ZEUS_SHARED_DATA) / "dbc/opendbc_gm/gm_global_a_powertrain.dbc";
    if (!std::filesystem::exists(dbc)) return nullptr;
    options.dbc_override = dbc;
  }
  auto loaded = vehicle_adapter::load_profile(
      std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/profiles" / (name + ".yaml"), options);
  if (!loaded) return nullptr;
  auto f = std::make_unique<Fixture>();
  f->profile = std::move(loaded).value();
  f->encoder = std::make_unique<vehicle_adapter::ProfileEncoder>(
      std::move(vehicle_adapter::ProfileEncoder::create(f->profile, kPeriod)).value());
  vehicle::ReportFrameEncoder reports(f->profile.car);
  vehicle::ReportValues values{};
  values[static_cast<std::size_t>(vehicle::ReportQuantity::kSpeed)] = 12.3;
  values[static_cast<std::size_t>(vehicle::ReportQuantity::kSteerAngle)] = 0.05;
  values[static_cast<std::size_t>(vehicle::ReportQuantity::kGear)] = 4;
  f->feedback.resize(kCycles);
  for (std::uint64_t c = 0; c < kCycles; ++c) {
    for (std::size_t i = 0; i < f->profile.car.reports.size(); ++i) {
      const auto divider = static_cast<std::uint64_t>(f->profile.car.reports[i].cycle_ns / kPeriod);
      if (divider == 0 || c % divider == 0) {
        f->feedback[c].push_back(reports.encode(i, values, 0, c % 4));
      }
    }
  }
  return f;
}

Fixture* fixture(const std::string& name) {
  static std::unique_ptr<Fixture> zeus_dbw = make_fixture("zeus_dbw");
  static std::unique_ptr<Fixture> gm = make_fixture("gm_global_a");
  return name == "zeus_dbw" ? zeus_dbw.get() : gm.get();
}

struct CountingSink final : safety::FrameSink {
  std::uint64_t frames = 0;
  std::uint8_t checksum = 0;
  void send(const dbc::CanFrame& frame) override {
    ++frames;
    checksum ^= frame.data[0];
  }
};

safety::Actuation actuation(std::uint64_t c) {
  safety::Actuation a;
  a.enable = true;
  a.steer_angle_rad = 0.001 * static_cast<double>(c % 100);
  a.accel_mps2 = -2.0 + 0.04 * static_cast<double>(c % 100);
  return a;
}

void encode_cycle(benchmark::State& state, const std::string& name) {
  auto* f = fixture(name);
  if (!f) return state.SkipWithError(("profile " + name + " not loadable").c_str());
  CountingSink sink;
  std::uint64_t c = 0;
  for (auto _ : state) {
    f->encoder->encode(actuation(c), {static_cast<safety::TimeNs>(c) * kPeriod, c}, sink);
    ++c;
  }
  benchmark::DoNotOptimize(sink.checksum);
  state.counters["frames_per_cycle"] =
      static_cast<double>(sink.frames) / static_cast<double>(state.iterations());
  state.counters["cycles/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void decode_cycle(benchmark::State& state, const std::string& name) {
  auto* f = fixture(name);
  if (!f) return state.SkipWithError(("profile " + name + " not loadable").c_str());
  vehicle_adapter::FeedbackDecoder decoder(f->profile.car);
  std::uint64_t c = 0, frames = 0;
  for (auto _ : state) {
    for (const auto& frame : f->feedback[c % kCycles]) {
      benchmark::DoNotOptimize(decoder.decode(frame, static_cast<safety::TimeNs>(c)));
      ++frames;
    }
    ++c;
  }
  benchmark::DoNotOptimize(decoder.report().speed_mps);
  state.counters["frames_per_cycle"] =
      static_cast<double>(frames) / static_cast<double>(state.iterations());
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}

void control_cycle(benchmark::State& state, const std::string& name) {
  auto* f = fixture(name);
  if (!f) return state.SkipWithError(("profile " + name + " not loadable").c_str());
  vehicle_adapter::FeedbackDecoder decoder(f->profile.car);
  CountingSink sink;
  std::uint64_t c = 0;
  for (auto _ : state) {
    for (const auto& frame : f->feedback[c % kCycles]) {
      benchmark::DoNotOptimize(decoder.decode(frame, static_cast<safety::TimeNs>(c)));
    }
    f->encoder->encode(actuation(c), {static_cast<safety::TimeNs>(c) * kPeriod, c}, sink);
    ++c;
  }
  benchmark::DoNotOptimize(sink.checksum);
  state.counters["cycles/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Baseline: the zeus_dbw command frames of one cycle built by signal name with the generic
// codec (lookups by name, range checks, an assignment list per frame).
void baseline_named_encode_cycle(benchmark::State& state) {
  auto* f = fixture("zeus_dbw");
  if (!f) return state.SkipWithError("profile zeus_dbw not loadable");
  const auto& db = *f->profile.car.dbc;
  std::uint64_t c = 0, frames = 0;
  std::uint8_t checksum = 0;
  for (auto _ : state) {
    const auto a = actuation(c);
    const double on = a.enable ? 1.0 : 0.0;
    const auto emit = [&](const char* message, std::vector<dbc::SignalAssignment> values) {
      dbc::EncodeOptions options;
      options.counter = c % 16;
      auto frame = dbc::encode_frame(*db.find_message(message), values, options);
      if (frame.ok()) checksum ^= frame.value().data[0];
      ++frames;
    };
    if (c % 2 == 0) emit("DBW_EnableCmd", {{"EnableRequest", on}, {"ClearFaults", 0.0}});
    emit("DBW_SteeringCmd",
         {{"SteerAngleCmd", a.steer_angle_rad}, {"SteerRateLimit", 0.6}, {"SteerCmdActive", on}});
    emit("DBW_AccelCmd", {{"AccelCmd", std::max(a.accel_mps2, -1.0)},
                          {"TorqueCmd", 0.0},
                          {"LongMode", 0.0},
                          {"LongCmdActive", on}});
    if (c % 2 == 0) {
      emit("DBW_BrakeCmd", {{"BrakeDecelCmd", std::max(0.0, -1.0 - a.accel_mps2)},
                            {"BrakeHold", 0.0},
                            {"BrakeCmdActive", on}});
    }
    if (c % 5 == 0) emit("DBW_GearCmd", {{"GearRequest", 0.0}});
    ++c;
  }
  benchmark::DoNotOptimize(checksum);
  state.counters["frames_per_cycle"] =
      static_cast<double>(frames) / static_cast<double>(state.iterations());
  state.counters["cycles/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(encode_cycle, zeus_dbw, std::string("zeus_dbw"));
BENCHMARK_CAPTURE(encode_cycle, gm_global_a, std::string("gm_global_a"));
BENCHMARK(baseline_named_encode_cycle);
BENCHMARK_CAPTURE(decode_cycle, zeus_dbw, std::string("zeus_dbw"));
BENCHMARK_CAPTURE(decode_cycle, gm_global_a, std::string("gm_global_a"));
BENCHMARK_CAPTURE(control_cycle, zeus_dbw, std::string("zeus_dbw"));
BENCHMARK_CAPTURE(control_cycle, gm_global_a, std::string("gm_global_a"));

}  // namespace

BENCHMARK_MAIN();
