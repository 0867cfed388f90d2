// Curvature commands in closed loop: a client sends a path curvature, zeusd turns it
// into the profile's commanded angle, the simulated car drives it, and the driven path's
// curvature — heading change over distance, from the simulator's ground truth — matches.
// atan(L*k) alone is a road-wheel angle, which the GM profile reads as a steering-wheel angle:
// sent as it is, the car would turn 16.8x too little.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <thread>

#include "support/bench.hpp"

namespace zeus::itest {
namespace {

using namespace std::chrono_literals;

// Heading change per metre driven between two ground-truth samples `window` apart.
double driven_curvature(Bench& bench, std::chrono::milliseconds window) {
  const auto before = bench.control().state();
  std::this_thread::sleep_for(window);
  const auto after = bench.control().state();
  const double turned =
      std::remainder(after.value("yaw_rad", 0.0) - before.value("yaw_rad", 0.0), 2.0 * M_PI);
  const double driven = after.value("distance_m", 0.0) - before.value("distance_m", 0.0);
  EXPECT_GT(driven, 3.0) << "the car hardly moved: " << after.dump();
  return driven > 0.0 ? turned / driven : 0.0;
}

void expect_drives_the_commanded_curvature(const std::string& name, BenchOptions options,
                                           double curvature_1pm, double tolerance) {
  Bench bench(name, std::move(options));
  const auto commander = bench.start_commander(
      name, {"--cruise", "3.0", "--curvature", std::to_string(curvature_1pm)});
  ASSERT_TRUE(bench.wait_for_mode("ENGAGED", 15s))
      << bench.zeusd().log() << commander->log() << read_file(bench.command_log(name));
  ASSERT_TRUE(
      bench.wait_for_sim([](const auto& s) { return s.value("speed_mps", 0.0) > 2.5; }, 20s))
      << bench.control().state().dump();
  std::this_thread::sleep_for(1500ms);  // the steering settles on its target
  const double driven = driven_curvature(bench, 3000ms);
  std::printf("%s: commanded curvature %.4f 1/m, driven %.4f 1/m (steer %.4f rad road wheel)\n",
              name.c_str(), curvature_1pm, driven, bench.control().state().value("steer_rad", 0.0));
  EXPECT_NEAR(driven, curvature_1pm, tolerance * std::abs(curvature_1pm));
}

// zeus_dbw commands the road-wheel angle (steer_ratio 1).
TEST(ZeusdCurvature, ZeusDbwDrivesTheCommandedCurvature) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  expect_drives_the_commanded_curvature("curv_dbw", {}, -0.02, 0.1);
}

// gm_global_a commands the steering-wheel angle (steer_ratio 16.8) through a torque loop.
TEST(ZeusdCurvature, GmDrivesTheCommandedCurvature) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  const auto dbc =
      std::filesystem::path(ZEUS_SHARED_DATA) / "dbc/opendbc_gm/gm_global_a_powertrain.dbc";
  if (!std::filesystem::exists(dbc)) GTEST_SKIP() << "opendbc GM DBC not found at " << dbc;
  BenchOptions options;
  options.profile = std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/profiles/gm_global_a.yaml";
  options.dbc = dbc;
  options.sim_args = {"--initial-gear", "drive"};  // the Bolt has no gear command
  expect_drives_the_commanded_curvature("curv_gm", std::move(options), 0.02, 0.15);
}

}  // namespace
}  // namespace zeus::itest
