// zeus-autonomy end to end: zeus-sim in lockstep, zeusd and the autonomy as real processes
// (autonomy_drive.hpp), judged by the simulator's judge. Each test prints the judge's numbers.
#include <gtest/gtest.h>

#include <fstream>
#include <iostream>

#include "autonomy_drive.hpp"

namespace zeus::itest {
namespace {

const std::filesystem::path kScenarios =
    std::filesystem::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data/scenarios";
const std::filesystem::path kOwn = std::filesystem::path(ZEUS_SOURCE_DIR) / "tests/reference/scenarios";

DriveResult drive_and_report(const std::filesystem::path& scenario, const std::string& name,
                             double max_sim_s) {
  DriveResult r = drive({scenario, name, max_sim_s});
  std::cout << name << ": " << judge_line(r.judge) << "\n  simulated " << r.sim_s << " s in "
            << r.wall_s << " s wall, autonomy exit "
            << (r.autonomy_exit ? std::to_string(*r.autonomy_exit) : "none") << "\n";
  return r;
}

std::string logs(const DriveResult& r) {
  auto tail = [](const std::string& s) { return s.size() > 6000 ? s.substr(s.size() - 6000) : s; };
  return "autonomy:\n" + tail(r.autonomy_log) + "\nzeusd:\n" + tail(r.zeusd_log) + "\nsim:\n" +
         tail(r.sim_log) + "\n(files in " + r.dir.string() + ")";
}

int count(const DriveResult& r, const char* key) {
  return r.judge["counts"].value(key, -1);
}

void expect_in_envelope(const DriveResult& r) {
  for (const char* key : {"accel_violations", "decel_violations", "jerk_violations",
                          "lateral_violations", "collisions", "stop_signs_run", "red_lights_run",
                          "pedestrians_not_yielded"})
    EXPECT_EQ(count(r, key), 0) << key;
  for (const auto& stop : r.judge["stops"]) {
    EXPECT_TRUE(stop.value("stopped", false)) << stop.dump();
    EXPECT_GE(stop.value("distance_m", -1.0), 0.0) << stop.dump();
    EXPECT_LE(stop.value("distance_m", 1.0), 0.30) << stop.dump();
  }
}

TEST(ZeusAutonomyDrive, ARouteThroughFiveWaypointsKeepsItsLaneAndStopsAtTheLine) {
  if (const auto missing = missing_drive_binaries(); !missing.empty())
    GTEST_SKIP() << "not built yet: " << missing;
  const auto r = drive_and_report(kOwn / "five_waypoints.yaml", "autonomy-five-waypoints", 80);
  ASSERT_TRUE(r.judge.is_object()) << logs(r);
  EXPECT_EQ(r.autonomy_exit, 0) << logs(r);
  EXPECT_TRUE(r.judge.value("route_completed", false)) << logs(r);
  EXPECT_LE(r.judge["lane_offset"].value("rms_m", 1.0), 0.10) << logs(r);
  EXPECT_LE(r.judge["lane_offset"].value("max_m", 1.0), 0.30) << logs(r);
  EXPECT_EQ(count(r, "lane_crossings"), 0);
  ASSERT_EQ(r.judge["stops"].size(), 1u) << logs(r);  // the all-way stop at node 5
  expect_in_envelope(r);
}

}  // namespace
}  // namespace zeus::itest
