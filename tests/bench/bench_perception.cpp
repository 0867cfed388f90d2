// LIDAR perception per HDL-64E revolution (rendered by the world simulator, decoded by
// hal/lidar): the voxel-grid pipeline against the plain-PCL pipeline doing the same steps
// (crop, RANSAC ground, Euclidean clusters) with stock PCL calls, on the same cloud.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "rendered_cloud.hpp"
#include "zeus/reference/perception/lidar_perception.hpp"
#include "zeus/reference/perception/pcl_pipeline.hpp"

namespace zeus::reference::testing {
namespace {

const std::filesystem::path kSztaki =
    std::filesystem::path(ZEUS_SHARED_DATA) / "velodyne" / "calibration" / "64e_s2.1-sztaki.xml";

// A busier street than the tests': parked cars along both sides, people, poles.
sim_world::Scene busy_street() {
  using namespace sim_world;
  Scene s = street_scene();
  for (int i = 0; i < 8; ++i) {
    s.boxes.push_back({Pose::from_xyz_rpy({-20.0 + 8 * i, -6, 0.75}, 0, 0, 0),
                       {2.25, 0.9, 0.75},
                       materials::kCarPaint});
    s.boxes.push_back({Pose::from_xyz_rpy({-16.0 + 8 * i, 8, 0.75}, 0, 0, 0),
                       {2.25, 0.9, 0.75},
                       materials::kCarPaint});
  }
  for (int i = 0; i < 10; ++i)
    s.cylinders.push_back({{-10.0 + 5 * i, 11}, 0.25, 0, 1.75, materials::kClothing});
  return s;
}

const std::vector<Eigen::Vector3f>* cloud() {
  static const std::optional<std::vector<Eigen::Vector3f>> c =
      []() -> std::optional<std::vector<Eigen::Vector3f>> {
    if (!std::filesystem::exists(kSztaki)) return std::nullopt;
    sim_world::LidarRig rig;
    rig.model = lidar::Model::kHdl64eS2;
    rig.calibration = lidar::load_calibration(kSztaki);
    return render_revolution(busy_street(), rig, 1.9);
  }();
  return c ? &*c : nullptr;
}

void BM_FastPerception(benchmark::State& state) {
  if (!cloud()) {
    state.SkipWithError("shared corpus (HDL-64E calibration) not present");
    return;
  }
  LidarPerception perception({});
  double t = 0;
  std::size_t clusters = 0;
  for (auto _ : state) {
    const PerceptionResult r = perception.process(*cloud(), t += 0.1);
    clusters = r.clusters.size();
  }
  state.counters["points"] = static_cast<double>(cloud()->size());
  state.counters["clusters"] = static_cast<double>(clusters);
}

void BM_PclPerception(benchmark::State& state) {
  if (!cloud()) {
    state.SkipWithError("shared corpus (HDL-64E calibration) not present");
    return;
  }
  std::size_t clusters = 0;
  for (auto _ : state) clusters = pcl_perception({}, *cloud()).clusters.size();
  state.counters["points"] = static_cast<double>(cloud()->size());
  state.counters["clusters"] = static_cast<double>(clusters);
}

BENCHMARK(BM_FastPerception)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclPerception)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace zeus::reference::testing

BENCHMARK_MAIN();
