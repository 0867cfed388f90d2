// World simulator costs: HDL-64E sweep ray casts per second with the grid against the brute-force
// caster in the same run (the town with parked cars), and a 1280x720 camera frame.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "zeus/sim_world/camera_renderer.hpp"
#include "zeus/sim_world/lidar_renderer.hpp"
#include "zeus/sim_world/sensor_suite.hpp"
#include "zeus/sim_world/session.hpp"
#include "zeus/sim_world/world.hpp"
#include "zeus/vehicle/profile.hpp"

namespace zeus::sim_world {
namespace {

const std::filesystem::path kSztaki =
    std::filesystem::path(ZEUS_SHARED_DATA) / "velodyne" / "calibration" / "64e_s2.1-sztaki.xml";

World& town() {
  static World world = [] {
    World w(load_map(std::filesystem::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data/town.osm"));
    for (int i = 0; i < 40; ++i) w.park_car({-190.0 + 9 * i, -5.5}, 0.0);
    w.add_actor(Actor::pedestrian("crossing", {{60, -6}, {60, 6}}));
    return w;
  }();
  return world;
}

template <typename Caster>
void BM_Hdl64Sweep(benchmark::State& state) {
  if (!std::filesystem::exists(kSztaki)) {
    state.SkipWithError("shared corpus not present");
    return;
  }
  LidarRig rig;
  rig.model = lidar::Model::kHdl64eS2;
  rig.calibration = lidar::load_calibration(kSztaki);
  rig.vehicle_from_lidar = Pose::from_xyz_rpy({0, 0, 1.9}, 0, 0, 0);
  const LidarRenderer renderer(rig);
  const Scene scene = town().scene(0);
  const Caster caster(scene);
  const PoseAtTime pose = [](std::int64_t t_ns) {
    return Pose::planar(10.0 * static_cast<double>(t_ns) * 1e-9, -1.75, 0);
  };
  const int packets = static_cast<int>(renderer.packets_per_second() / 10);  // 10 Hz sweep
  std::array<std::uint8_t, lidar::kDataPacketBytes> out{};
  std::int64_t t = 0;
  const double period_ns = 1e9 / renderer.packets_per_second();
  const std::uint64_t rays_before = renderer.rays_cast();
  for (auto _ : state) {
    for (int i = 0; i < packets; ++i) {
      renderer.data_packet(t, caster, pose, out);
      t += static_cast<std::int64_t>(period_ns);
    }
    benchmark::DoNotOptimize(out);
  }
  state.counters["rays_per_s"] = benchmark::Counter(
      static_cast<double>(renderer.rays_cast() - rays_before), benchmark::Counter::kIsRate);
  state.counters["sweeps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  // Every return is one firing to render, whether it casts one ray, two (where the two-point
  // correction bends the beam) or none (a dropout).
  state.counters["returns_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * packets *
                             lidar::kBlocksPerPacket * lidar::kReturnsPerBlock,
                         benchmark::Counter::kIsRate);
}
BENCHMARK_TEMPLATE(BM_Hdl64Sweep, GridCaster)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_Hdl64Sweep, BruteForceCaster)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CameraFrame1280x720(benchmark::State& state) {
  CameraRig rig;
  rig.intrinsics.model = DistortionModel::kPlumbBob;
  rig.intrinsics.distortion = {-0.25, 0.07, 0.0005, -0.0008, 0};
  rig.vehicle_from_camera = forward_camera_mount({1.5, 0, 1.4});
  const CameraRenderer renderer(rig);
  const Scene scene = town().scene(0);
  std::uint64_t frame = 0;
  for (auto _ : state) {
    const cv::Mat image = renderer.render(scene, Pose::planar(-150, -1.75, 0), frame++);
    benchmark::DoNotOptimize(image.data);
  }
}
BENCHMARK(BM_CameraFrame1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();

// zeus-sim's work for one simulated second, in lockstep steps of 10 ms: the car (ECU, model,
// CAN reports), the world and the judge, an HDL-64E at 10 Hz, a 1280x720 camera at 15 Hz
// (rendered and JPEG-encoded) and 10 Hz NMEA, on one thread. real_time_factor = simulated
// seconds per wall second (>= 1: the machine keeps up; with zeusd and a client beside it
// they share the cores).
void BM_RealTimeFactorHdl64Camera(benchmark::State& state) {
  if (!std::filesystem::exists(kSztaki)) {
    state.SkipWithError("shared corpus not present");
    return;
  }
  const std::filesystem::path data = std::filesystem::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data";
  const Scenario scenario = load_scenario(data / "scenarios/default.yaml");
  auto loaded = vehicle::load_profile(vehicle::shipped_profile("zeus_dbw"));
  if (!loaded) {
    state.SkipWithError(loaded.error_message().c_str());
    return;
  }
  const vehicle::Profile car = std::move(loaded).value();
  Session session(scenario, scenario_map(scenario), car, {});
  session.handle({{"cmd", "override"}, {"accel_pedal_pct", 20}, {"duration_s", 0}});
  const SensorRig rig = load_rig(data / "rigs/hdl64e_s2.yaml");
  LidarStream lidar(rig.lidar, 0);
  CameraStream camera(rig.camera);
  GnssStream gnss(session.map(), rig, scenario.noise.gnss, 1, {}, 0);
  std::uint64_t bytes = 0;
  const ByteSink count = [&](std::span<const std::uint8_t> b) { bytes += b.size(); };
  std::vector<dbc::CanFrame> frames;
  for (auto _ : state) {
    for (int step = 0; step < 100; ++step) {
      const std::int64_t t = session.now_ns() + 10'000'000;
      frames.clear();
      session.advance(t, frames);
      gnss.run_until(session, t, count);
      lidar.run_until(session, t, false, count, count);
      camera.run_until(session, t, false, count);
    }
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(lidar.rays_cast()), benchmark::Counter::kIsRate);
  state.counters["camera_frames"] = static_cast<double>(camera.frames());
  state.counters["wire_MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_RealTimeFactorHdl64Camera)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace zeus::sim_world

BENCHMARK_MAIN();
