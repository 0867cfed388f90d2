// The HDL-64E S2 with the sztaki calibration (shared corpus): per-laser corrections, two-point
// ranges and offsets inverted so the driver's decoder puts the ground where it is.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "lidar_test_util.hpp"

namespace zeus::sim_world {
namespace {

const std::filesystem::path kSztaki =
    std::filesystem::path(ZEUS_SHARED_DATA) / "velodyne" / "calibration" / "64e_s2.1-sztaki.xml";

TEST(SimWorldLidarCorpus, Hdl64GroundAndWallWithinTheNoise) {
  if (!std::filesystem::exists(kSztaki)) GTEST_SKIP() << "shared corpus not present: " << kSztaki;
  LidarRig rig;
  rig.model = lidar::Model::kHdl64eS2;
  rig.calibration = lidar::load_calibration(kSztaki);
  rig.vehicle_from_lidar = Pose::from_xyz_rpy({0, 0, 1.9}, 0, 0, 0);
  rig.noise = {0.02, 0.0};
  Scene scene;
  Box wall;
  wall.pose = Pose::from_xyz_rpy({0, 12.5, 3}, 0, 0, 0);
  wall.half_extent = {30, 0.5, 3};  // face at y = 12
  scene.boxes.push_back(wall);
  const GridCaster caster(scene);
  const LidarRenderer renderer(rig);
  const auto points = test::sweep(
      renderer, caster, [](std::int64_t) { return Pose{}; }, 0);
  std::size_t ground = 0, on_wall = 0;
  double worst = 0;
  for (const test::WorldPoint& p : points) {
    // Each return belongs to the nearer of the two planes (the wall's foot touches the ground).
    const bool wall_hit = std::fabs(p.world.x) < 30 && std::fabs(p.world.y - 12.0) < p.world.z;
    const double error = wall_hit ? p.world.y - 12.0 : p.world.z;
    (wall_hit ? on_wall : ground) += 1;
    worst = std::max(worst, std::fabs(error));
  }
  EXPECT_GT(ground, 50000u);
  EXPECT_GT(on_wall, 10000u);
  EXPECT_LT(worst, 0.12);  // 6 sigma
}

}  // namespace
}  // namespace zeus::sim_world
