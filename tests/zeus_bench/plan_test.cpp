// The bench's zeusd configuration publishes the simulator's own sensor mounts: zeusd's reader
// takes the generated file, and its transforms are the rig's T_vehicle_lidar, T_vehicle_camera
// and the GNSS antenna's place, on the frames the bench's drivers publish.
#include "zeus/bench/plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "zeus/bench/scenario.hpp"
#include "zeus/daemon/config.hpp"
#include "zeus/daemon/transforms_config.hpp"
#include "zeus/sim_world/rig.hpp"

namespace zeus::bench {
namespace {

namespace fs = std::filesystem;

double max_difference(const std::array<std::array<double, 4>, 4>& m, const sim_world::Pose& p) {
  double d = 0;
  const double t[3] = {p.t.x, p.t.y, p.t.z};
  for (std::size_t r = 0; r < 3; ++r) {
    for (std::size_t c = 0; c < 3; ++c) d = std::max(d, std::abs(m[r][c] - p.r[r][c]));
    d = std::max(d, std::abs(m[r][3] - t[r]));
  }
  return d;
}

TEST(BenchPlan, ZeusdPublishesTheSimulatorsSensorMounts) {
  const fs::path dir = fs::path(ZEUS_BINARY_DIR) / "bench_plan_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "bin");
  for (const char* exe : {"zeus-sim", "zeusd"}) std::ofstream(dir / "bin" / exe) << "#!/bin/sh\n";
  const Paths paths{dir / "bin", ZEUS_SOURCE_DIR, dir};
  const fs::path scenario_file =
      fs::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data/scenarios/default.yaml";
  const BenchScenario scenario = load_scenario(scenario_file);
  ASSERT_TRUE(scenario.rig.file.has_value()) << "the default scenario names its rig";
  BenchOptions options;
  options.client = ClientKind::kNone;
  const Plan plan = make_plan(options, paths, 7, "plan_test", scenario, dir / "route.yaml", {});

  const daemon::DaemonConfig config = daemon::parse_config(plan.zeusd_config, dir / "zeusd.yaml");
  ASSERT_EQ(config.transforms.size(), 3u) << plan.zeusd_config;
  const sim_world::SensorRig rig = sim_world::load_rig(*scenario.rig.file);
  const auto& lidar = config.transforms[0];
  const auto& camera = config.transforms[1];
  const auto& gnss = config.transforms[2];
  EXPECT_EQ(lidar.parent, "base_link");
  EXPECT_EQ(camera.parent, "base_link");
  EXPECT_EQ(gnss.parent, "base_link");
  EXPECT_LT(max_difference(lidar.transform.matrix(), rig.lidar.vehicle_from_lidar), 1e-12);
  EXPECT_LT(max_difference(camera.transform.matrix(), rig.camera.rig.vehicle_from_camera), 1e-12);
  sim_world::Pose antenna;  // unrotated, at the antenna
  antenna.t = rig.gnss_antenna;
  EXPECT_LT(max_difference(gnss.transform.matrix(), antenna), 1e-12);
  // Every driver's frame is in the tree and every leaf is a driver's: zeusd warns of neither.
  std::vector<std::string> driver_frames;
  for (const auto& driver : config.drivers) driver_frames.push_back(driver.frame_id);
  const auto mismatches = daemon::frame_mismatches(config.transforms, driver_frames);
  EXPECT_TRUE(mismatches.unplaced.empty()) << plan.zeusd_config;
  EXPECT_TRUE(mismatches.unpublished.empty()) << plan.zeusd_config;
  // The children are the frames the drivers stamp their samples with.
  std::vector<std::string> frames;
  for (const auto& driver : config.drivers) frames.push_back(driver.frame_id);
  EXPECT_NE(std::find(frames.begin(), frames.end(), lidar.child), frames.end()) << lidar.child;
  EXPECT_NE(std::find(frames.begin(), frames.end(), camera.child), frames.end()) << camera.child;
  for (const auto& driver : config.drivers) {
    if (driver.kind == daemon::DriverKind::kLidar) {
      EXPECT_EQ(driver.frame_id, lidar.child);
    }
    if (driver.kind == daemon::DriverKind::kCamera) {
      EXPECT_EQ(driver.frame_id, camera.child);
    }
  }
}

}  // namespace
}  // namespace zeus::bench
