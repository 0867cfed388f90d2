// End-to-end extrinsics on ACFR's 20 VLP-16 + fisheye poses: reading, corner detection, board
// search in the whole clouds, matching, closed form, Ceres refinement and covariance.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "zeus/calibration/camera_io.hpp"
#include "zeus/calibration/dataset.hpp"
#include "zeus/calibration/extrinsics.hpp"

namespace zc = zeus::calibration;

static void BM_AcfrExtrinsicsEndToEnd(benchmark::State& state) {
  const std::filesystem::path dir = std::filesystem::path(ZEUS_SHARED_DATA) / "calib/acfr_vlp16";
  if (!std::filesystem::is_directory(dir)) {
    state.SkipWithError("corpus folder absent");
    return;
  }
  const zc::BoardSpec board{7, 5, 0.095, 0.85, 0.61, 0.0, 0.0};
  const auto camera = zc::read_camera(dir / "camera_info.yaml");
  const auto pairs = zc::find_pairs(dir, "_full", true);
  const zc::ExtrinsicsOptions options;
  for (auto _ : state) {
    auto poses = zc::load_poses(pairs, camera, board, options, {}, 2);
    const auto result = zc::calibrate_extrinsics(poses, camera, board, options);
    benchmark::DoNotOptimize(result.camera_lidar.translation);
    state.counters["poses_used"] = result.used;
  }
}
BENCHMARK(BM_AcfrExtrinsicsEndToEnd)->Unit(benchmark::kSecond)->Iterations(1);

BENCHMARK_MAIN();
