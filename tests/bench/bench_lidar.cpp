// Velodyne decode throughput in packets/s on one core. Packets come from the simulator (the
// default scene, one whole revolution): HDL-64E S2 through the sztaki calibration, VLP-16 and
// HDL-32E through their builtin ones. Baselines in the same run: memcpy of the same packets
// (the floor any decoder must touch) and the per-point scalar decoder the lane decoder
// replaced (tests/lidar/reference_decoder.hpp), on the same packets.
#include <benchmark/benchmark.h>

#include <cstring>
#include <filesystem>

#include "../lidar/reference_decoder.hpp"
#include "zeus/lidar/decoder.hpp"
#include "zeus/lidar/scanner.hpp"
#include "zeus/sim_lidar/velodyne_simulator.hpp"

namespace {

using namespace zeus;

const std::filesystem::path kSztaki =
    std::filesystem::path(ZEUS_SHARED_DATA) / "velodyne" / "calibration" / "64e_s2.1-sztaki.xml";
constexpr std::int64_t kStart = 1797156000LL * 1'000'000'000;

struct Capture {
  lidar::Model model;
  lidar::Calibration calibration;
  std::vector<std::array<std::uint8_t, lidar::kDataPacketBytes>> packets;
  double period_ns = 0;
};

Capture make_capture(lidar::Model model, lidar::Calibration calibration) {
  sim_lidar::SimulatorConfig config;
  config.model = model;
  config.calibration = calibration;
  config.start_utc_ns = kStart;
  sim_lidar::VelodyneSimulator sim(config);
  Capture capture{model, std::move(calibration), {}, 1e9 / sim.packets_per_second()};
  const int turn = static_cast<int>(sim.packets_per_second() / 10.0) + 1;
  capture.packets.resize(static_cast<std::size_t>(turn));
  for (int n = 0; n < turn; ++n)
    sim.data_packet(kStart + static_cast<std::int64_t>(n * capture.period_ns), capture.packets[n]);
  return capture;
}

const Capture* hdl64() {
  static const Capture* capture =
      std::filesystem::exists(kSztaki)
          ? new Capture(make_capture(lidar::Model::kHdl64eS2, lidar::load_calibration(kSztaki)))
          : nullptr;
  return capture;
}

const Capture& vlp16() {
  static const Capture capture =
      make_capture(lidar::Model::kVlp16, lidar::builtin_calibration(lidar::Model::kVlp16));
  return capture;
}

const Capture& hdl32e() {
  static const Capture capture =
      make_capture(lidar::Model::kHdl32e, lidar::builtin_calibration(lidar::Model::kHdl32e));
  return capture;
}

void BM_MemcpyPacketsBaseline(benchmark::State& state) {
  const Capture* c = hdl64();
  if (!c) return state.SkipWithError("shared corpus missing: 64e_s2.1-sztaki.xml");
  std::array<std::uint8_t, lidar::kDataPacketBytes> sink{};
  std::size_t i = 0;
  for (auto _ : state) {
    std::memcpy(sink.data(), c->packets[i].data(), sink.size());
    benchmark::DoNotOptimize(sink.data());
    benchmark::ClobberMemory();
    i = (i + 1) % c->packets.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// Validate + decode each packet to points, as the scanner does; Decoder is the lane decoder or
// the scalar reference.
template <typename Decoder>
void decode_bench(benchmark::State& state, const Capture& c) {
  const Decoder decoder(c.model, c.calibration);
  lidar::DataPacket packet;
  std::vector<lidar::LidarPoint> points;
  points.reserve(400);
  std::size_t i = 0, total_points = 0;
  for (auto _ : state) {
    points.clear();
    if (lidar::decode_data_packet(c.packets[i], packet)) state.SkipWithError("bad packet");
    total_points += decoder.decode(packet, 0.0f, points);
    benchmark::DoNotOptimize(points.data());
    i = (i + 1) % c.packets.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["points_per_packet"] =
      static_cast<double>(total_points) / static_cast<double>(state.iterations());
}

void BM_DecodeHdl64eS2Sztaki(benchmark::State& state) {
  const Capture* c = hdl64();
  if (!c) return state.SkipWithError("shared corpus missing: 64e_s2.1-sztaki.xml");
  decode_bench<lidar::VelodyneDecoder>(state, *c);
}

void BM_ReferenceDecodeHdl64eS2Sztaki(benchmark::State& state) {
  const Capture* c = hdl64();
  if (!c) return state.SkipWithError("shared corpus missing: 64e_s2.1-sztaki.xml");
  decode_bench<lidar::reference::ScalarDecoder>(state, *c);
}

void BM_DecodeVlp16(benchmark::State& state) {
  decode_bench<lidar::VelodyneDecoder>(state, vlp16());
}

void BM_ReferenceDecodeVlp16(benchmark::State& state) {
  decode_bench<lidar::reference::ScalarDecoder>(state, vlp16());
}

void BM_DecodeHdl32e(benchmark::State& state) {
  decode_bench<lidar::VelodyneDecoder>(state, hdl32e());
}

void BM_ReferenceDecodeHdl32e(benchmark::State& state) {
  decode_bench<lidar::reference::ScalarDecoder>(state, hdl32e());
}

// The whole per-packet path of the driver: validation, decode, revolution cut, time join.
void BM_ScannerHdl64eS2Sztaki(benchmark::State& state) {
  const Capture* c = hdl64();
  if (!c) return state.SkipWithError("shared corpus missing: 64e_s2.1-sztaki.xml");
  lidar::ScannerConfig config;
  config.model = c->model;
  config.calibration = c->calibration;
  std::size_t clouds = 0;
  lidar::LidarScanner scanner(config, [&](lidar::PointCloud&& cloud) {
    benchmark::DoNotOptimize(cloud.points.data());
    ++clouds;
  });
  std::size_t i = 0;
  std::int64_t t = kStart;
  for (auto _ : state) {
    scanner.on_data_packet(c->packets[i], t);
    t += static_cast<std::int64_t>(c->period_ns);
    i = (i + 1) % c->packets.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["revolutions"] = static_cast<double>(clouds);
}

BENCHMARK(BM_MemcpyPacketsBaseline);
BENCHMARK(BM_ReferenceDecodeHdl64eS2Sztaki);
BENCHMARK(BM_DecodeHdl64eS2Sztaki);
BENCHMARK(BM_ScannerHdl64eS2Sztaki);
BENCHMARK(BM_ReferenceDecodeVlp16);
BENCHMARK(BM_DecodeVlp16);
BENCHMARK(BM_ReferenceDecodeHdl32e);
BENCHMARK(BM_DecodeHdl32e);

}  // namespace

BENCHMARK_MAIN();
