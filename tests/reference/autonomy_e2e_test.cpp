// zeus-autonomy end to end: zeus-sim in lockstep, zeusd and the autonomy as real processes
// (autonomy_drive.hpp), judged by the simulator's judge. Each test prints the judge's numbers.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iostream>

#include "autonomy_drive.hpp"

namespace zeus::itest {
namespace {

const std::filesystem::path kScenarios =
    std::filesystem::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data/scenarios";
const std::filesystem::path kOwn =
    std::filesystem::path(ZEUS_SOURCE_DIR) / "tests/reference/scenarios";

DriveResult drive_and_report(const std::filesystem::path& scenario, const std::string& name,
                             double max_sim_s, bool camera = false) {
  DriveOptions options;
  options.scenario = scenario, options.test_name = name, options.max_sim_s = max_sim_s;
  options.camera = camera;
  // No retry here: the test binary's main() runs a failed test once more only when a probe
  // measured a stall of the machine in the same run (tests/integration/support/itest_main.cpp).
  DriveResult r = drive(options);
  if (!r.machine_stall.empty()) std::cout << name << ": " << r.machine_stall << "\n";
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
  for (const char* key :
       {"accel_violations", "decel_violations", "jerk_violations", "lateral_violations",
        "collisions", "stop_signs_run", "red_lights_run", "pedestrians_not_yielded"})
    EXPECT_EQ(count(r, key), 0) << key;
  for (const auto& stop : r.judge["stops"]) {
    EXPECT_TRUE(stop.value("stopped", false)) << stop.dump();
    EXPECT_GE(stop.value("distance_m", -1.0), 0.0) << stop.dump();
    EXPECT_LE(stop.value("distance_m", 1.0), 0.30) << stop.dump();
  }
}

#define SKIP_UNLESS_BUILT()                                              \
  do {                                                                   \
    if (const auto missing = missing_drive_binaries(); !missing.empty()) \
      GTEST_SKIP() << "not built yet: " << missing;                      \
  } while (false)

TEST(ZeusAutonomyDrive, ARouteThroughFiveWaypointsKeepsItsLaneAndStopsAtTheLine) {
  SKIP_UNLESS_BUILT();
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

// A copy of a shipped scenario with faults appended (its paths made absolute).
std::filesystem::path with_faults(const std::string& scenario, const std::string& name,
                                  const std::string& faults) {
  // Beside the drive's own directory, which the drive starts afresh.
  const auto dir = std::filesystem::path(ZEUS_BINARY_DIR) / "itest" / (name + "-scenario");
  std::filesystem::create_directories(dir);
  std::ifstream in(kScenarios / (scenario + ".yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::string data = (std::filesystem::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data").string();
  for (const char* key : {"map: ../", "rig: ../"}) {
    const auto at = text.find(key);
    if (at != std::string::npos)
      text.replace(at, std::strlen(key), std::string(key, 5) + data + "/");
  }
  const auto path = dir / "scenario.yaml";
  std::ofstream(path) << text << "faults:\n" << faults;
  return path;
}

TEST(ZeusAutonomyDrive, LaneKeepingStopSignThroughTheTunnel) {
  SKIP_UNLESS_BUILT();
  const auto r =
      drive_and_report(kScenarios / "lane_keeping_stop_signs.yaml", "autonomy-lane-keeping", 90);
  ASSERT_TRUE(r.judge.is_object()) << logs(r);
  EXPECT_EQ(r.autonomy_exit, 0) << logs(r);
  EXPECT_TRUE(r.judge.value("route_completed", false)) << logs(r);
  EXPECT_EQ(count(r, "lane_crossings"), 0) << logs(r);
  ASSERT_GE(r.judge["stops"].size(), 1u) << logs(r);
  expect_in_envelope(r);
}

// The VLP-16's rows are 1 m apart at 30 m: the pedestrians beside the lane are seen (one
// cluster each, person-sized by their top return) from there, early enough to slow down.
TEST(ZeusAutonomyDrive, StopsForTheCrossingPedestrianAndPassesTheStandingOne) {
  SKIP_UNLESS_BUILT();
  const auto r =
      drive_and_report(kScenarios / "pedestrian_crosswalk.yaml", "autonomy-pedestrians", 70);
  ASSERT_TRUE(r.judge.is_object()) << logs(r);
  EXPECT_EQ(r.autonomy_exit, 0) << logs(r);
  EXPECT_TRUE(r.judge.value("route_completed", false)) << logs(r);
  expect_in_envelope(r);
  // It stopped for the pedestrian: it stood still on the way.
  EXPECT_NE(r.autonomy_log.find("stop pedestrian"), std::string::npos) << logs(r);
}

TEST(ZeusAutonomyDrive, KeepsBothSpeedZoneLimits) {
  SKIP_UNLESS_BUILT();
  // The camera too: King Street's signal at x = 196 m flashes yellow (read, then passed).
  const auto r = drive_and_report(kScenarios / "speed_zone.yaml", "autonomy-speed-zone", 90, true);
  ASSERT_TRUE(r.judge.is_object()) << logs(r);
  EXPECT_EQ(r.autonomy_exit, 0) << logs(r);
  EXPECT_TRUE(r.judge.value("route_completed", false)) << logs(r);
  EXPECT_LE(r.judge["max"].value("over_limit_mps", 9.0), 0.5) << logs(r);
  expect_in_envelope(r);
}

TEST(ZeusAutonomyDrive, PassesTheStaticObstacleInTheOncomingLane) {
  SKIP_UNLESS_BUILT();
  const auto r = drive_and_report(kScenarios / "static_obstacle.yaml", "autonomy-obstacle", 60);
  ASSERT_TRUE(r.judge.is_object()) << logs(r);
  EXPECT_EQ(r.autonomy_exit, 0) << logs(r);
  EXPECT_TRUE(r.judge.value("route_completed", false)) << logs(r);
  EXPECT_EQ(count(r, "collisions"), 0) << logs(r);
  expect_in_envelope(r);
}

// The deer standing at the west edge is seen from 30 m and slowed for (2 m/s); it bolts
// (6 m/s) when the car is 10 m away, its track predicts it into the corridor, and the car
// brakes beyond its comfort limits, inside the envelope.
TEST(ZeusAutonomyDrive, DoesNotHitTheDeer) {
  SKIP_UNLESS_BUILT();
  const auto r = drive_and_report(kScenarios / "deer.yaml", "autonomy-deer", 60);
  ASSERT_TRUE(r.judge.is_object()) << logs(r);
  EXPECT_EQ(count(r, "collisions"), 0) << logs(r);
  EXPECT_EQ(r.autonomy_exit, 0) << logs(r);
  expect_in_envelope(r);
}

TEST(ZeusAutonomyDrive, StopsAtRedAndGoesAtGreenReadFromTheCamera) {
  SKIP_UNLESS_BUILT();
  const auto r =
      drive_and_report(kScenarios / "traffic_light.yaml", "autonomy-traffic-light", 80, true);
  ASSERT_TRUE(r.judge.is_object()) << logs(r);
  EXPECT_EQ(r.autonomy_exit, 0) << logs(r);
  EXPECT_TRUE(r.judge.value("route_completed", false)) << logs(r);
  ASSERT_GE(r.judge["stops"].size(), 1u) << logs(r);  // it stopped at the red
  expect_in_envelope(r);
}

// Faults: the process says why and stops the car itself; zeusd (every driver's reaction is
// warn here) never has to. The car stands, held by the process, until the drive ends: then
// the process is told to stop and disengages, which is zeusd's one way out of ENGAGED (to
// SAFE_STOP, complete at once at a standstill). Any other SAFE_STOP (the command watchdog, a
// health stop, an estop) or a FAULT is zeusd stopping the car.
void expect_own_stop(const DriveResult& r, const std::string& why) {
  const auto said = r.autonomy_log.find("stopping the car: " + why);
  EXPECT_NE(said, std::string::npos) << logs(r);
  for (auto at = r.zeusd_log.find("to=SAFE_STOP"); at != std::string::npos;
       at = r.zeusd_log.find("to=SAFE_STOP", at + 1)) {
    const auto line = r.zeusd_log.substr(at, r.zeusd_log.find('\n', at) - at);
    EXPECT_NE(line.find("event=disengage"), std::string::npos) << line << "\n" << logs(r);
  }
  EXPECT_EQ(r.zeusd_log.find("to=FAULT"), std::string::npos) << logs(r);
  // That disengage is the drive's end, after the process's own stop.
  const auto end = r.autonomy_log.find("asked to stop (signal)");
  EXPECT_NE(end, std::string::npos) << logs(r);
  if (said != std::string::npos && end != std::string::npos) {
    EXPECT_LT(said, end);
  }
  const auto last = r.autonomy_log.rfind("t=");
  ASSERT_NE(last, std::string::npos);
  EXPECT_NE(r.autonomy_log.find("speed  0.0 m/s", last), std::string::npos)
      << r.autonomy_log.substr(last);
}

// Not passing yet: when the LIDAR stream stops, zeusd's own watchdog safe-stops the car before
// the process does (it should stop first), and its stop exceeds the jerk envelope (8.2 m/s^3).
TEST(ZeusAutonomyDrive, ALidarThatStopsStopsTheCar) {
  SKIP_UNLESS_BUILT();
  const auto scenario = with_faults("lane_keeping_stop_signs", "autonomy-lidar-stop",
                                    "  - {t_s: 12, kind: sensor_stop, sensor: lidar}\n");
  const auto r = drive_and_report(scenario, "autonomy-lidar-stop", 28);
  expect_own_stop(r, "the LIDAR stream 'lidar' stopped");
  expect_in_envelope(r);
}

// Not passing yet: the jump is detected and said, but the car is steered off its lane first
// (lane offset max 3.9 m, one lane crossing) and zeusd safe-stops before the process does.
TEST(ZeusAutonomyDrive, AGnssJumpStopsTheCar) {
  SKIP_UNLESS_BUILT();
  const auto scenario = with_faults("lane_keeping_stop_signs", "autonomy-gnss-jump",
                                    "  - {t_s: 12, kind: gnss_jump, offset_m: [3, 0]}\n");
  const auto r = drive_and_report(scenario, "autonomy-gnss-jump", 28);
  expect_own_stop(r, "localisation: the GNSS jumped");
  expect_in_envelope(r);
}

TEST(ZeusAutonomyDrive, NoRouteIsSaidAndTheCarIsNotEngaged) {
  SKIP_UNLESS_BUILT();
  const auto dir = std::filesystem::path(ZEUS_BINARY_DIR) / "itest" / "autonomy-no-route-scenario";
  std::filesystem::create_directories(dir);
  const auto scenario = dir / "scenario.yaml";
  std::ofstream(scenario) << "map: " << ZEUS_SOURCE_DIR << "/hal/sim/world/data/town.osm\n"
                          << "start: {x: -150, y: -1.75, yaw_deg: 0, gear: drive}\n"
                          << "route: [[-150, -1.75], [500, 500]]\n";
  const auto r = drive_and_report(scenario, "autonomy-no-route", 10);
  EXPECT_EQ(r.autonomy_exit, 1) << logs(r);
  EXPECT_NE(r.autonomy_log.find("stopping: no route: no lane within 4.0 m of waypoint 1 "
                                "(500.00, 500.00); the car is not engaged"),
            std::string::npos)
      << logs(r);
  EXPECT_EQ(r.zeusd_log.find("to=ENGAGED"), std::string::npos) << logs(r);
}

}  // namespace
}  // namespace zeus::itest
