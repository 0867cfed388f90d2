// Scenario and rig files: the shipped ones load and build their worlds; bad input is an error
// at file:line:col naming the key.
#include "zeus/sim_world/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "zeus/hal/config_error.hpp"
#include "zeus/sim_world/rig.hpp"

namespace zeus::sim_world {
namespace {

const std::filesystem::path kData = std::filesystem::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data";

std::string error_of(const std::string& yaml) {
  try {
    parse_scenario(yaml, kData / "scenarios/test.yaml");
  } catch (const hal::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SimWorldScenario, EveryShippedScenarioLoadsWithItsMapAndRig) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kData / "scenarios")) {
    SCOPED_TRACE(entry.path().string());
    const Scenario s = load_scenario(entry.path());
    const Map map = scenario_map(s);
    const World world = build_world(s, map);
    EXPECT_EQ(world.actors().size(), s.actors.size());
    EXPECT_GE(s.route.size(), 2u);
    ASSERT_TRUE(s.rig_path.has_value());
    const SensorRig rig = load_rig(*s.rig_path);
    EXPECT_EQ(rig.camera.rig.intrinsics.width, 1280);
    // The start pose is on a road, in a lane going the start's way.
    EXPECT_NE(map.road_at({s.start.x, s.start.y}), nullptr);
    ++count;
  }
  EXPECT_EQ(count, 7);
}

TEST(SimWorldScenario, AllFieldsAreRead) {
  const Scenario s = parse_scenario(R"(map: ../town.osm
seed: 9
start: {x: 1, y: 2, yaw_deg: 90, speed_mps: 3, gear: drive}
route: [[1, 2], [3, 4]]
actors:
  - {kind: deer, name: d, path: [[0, 0], [1, 0]]}
  - {kind: box, name: b, position: [5, 6], yaw_deg: 45, size: [1, 2, 3]}
lights:
  - {node: 2, green_s: 5, mode: flashing_red}
speed_zones:
  - {from: [0, 0], to: [10, 10], limit_mph: 19.7}
noise: {lidar_range_sigma_m: 0.03, gnss: {bias_m: [0.7, 0.9]}}
judge: {max_jerk_mps3: 4}
faults:
  - {t_s: 3, kind: gnss_jump, offset_m: [3, 0], duration_s: 2}
  - {t_s: 4, kind: driver_override, brake_pedal_pct: 30, duration_s: 1}
  - {t_s: 5, kind: sensor_stop, sensor: lidar}
)",
                                    kData / "scenarios/x.yaml");
  EXPECT_EQ(s.map_path, kData / "town.osm");
  EXPECT_EQ(s.seed, 9u);
  EXPECT_NEAR(s.start.yaw_rad, 1.5707963, 1e-6);
  EXPECT_EQ(s.actors[0].trigger_distance_m, 10);  // a deer bolts at 10 m unless told
  EXPECT_EQ(s.actors[1].size.z, 3);
  EXPECT_NEAR(s.speed_zones[0].limit_mps, 8.8067, 1e-3);
  EXPECT_EQ(s.lights[0].mode, LightMode::kFlashingRed);
  EXPECT_EQ(s.judge.max_jerk_mps3, 4);
  EXPECT_EQ(s.faults[0].offset_m.x, 3);
  EXPECT_TRUE(s.faults[2].active(100));  // no duration: for good
  EXPECT_FALSE(s.faults[0].active(5.0));
}

TEST(SimWorldScenario, BadInputNamesTheFileLineColumnAndKey) {
  const std::string base = "map: ../town.osm\nstart: {x: 0, y: 0}\n";
  EXPECT_EQ(error_of(base + "actors:\n  - {kind: unicorn, name: u}\n"),
            (kData / "scenarios/test.yaml").string() +
                ":4:12: actors[0].kind: not one of pedestrian|deer|car|box|parked_car (unicorn)");
  EXPECT_NE(error_of(base + "startt: 1\n").find(":3:1: startt: unknown key"), std::string::npos)
      << error_of(base + "startt: 1\n");
  EXPECT_NE(error_of(base + "route: [[1, 2, 3]]\n").find("route[0]"), std::string::npos);
  EXPECT_NE(error_of("map: x.osm\n").find("start: missing"), std::string::npos);
  EXPECT_NE(error_of(base + "faults:\n  - {t_s: 1, kind: sensor_stop, sensor: radar}\n")
                .find("faults[0].sensor"),
            std::string::npos);
  EXPECT_NE(error_of(base + "speed_zones:\n  - {from: [0, 0], to: [1, 1]}\n")
                .find("exactly one of limit_mph"),
            std::string::npos);
}

TEST(SimWorldScenario, AMisCalibratedRigMovesTheCamera) {
  const SensorRig good = load_rig(kData / "rigs/default.yaml");
  // The camera 0.3 m ahead of and 0.4 m below the LIDAR at (1.2, 0, 1.9).
  EXPECT_NEAR(good.camera.rig.vehicle_from_camera.t.x, 1.5, 1e-9);
  EXPECT_NEAR(good.camera.rig.vehicle_from_camera.t.z, 1.5, 1e-9);
  const SensorRig bad = parse_rig(R"(camera:
  T_camera_lidar:
    - [0, -1, 0, 0.1]
    - [0, 0, -1, -0.4]
    - [1, 0, 0, -0.3]
    - [0, 0, 0, 1]
)",
                                  kData / "rigs/x.yaml");
  EXPECT_NEAR(bad.camera.rig.vehicle_from_camera.t.y, 0.1, 1e-9);  // x_cam = -y_vehicle
  try {
    parse_rig(
        "camera:\n  T_camera_lidar: [[1, 0, 0, 0], [0, 2, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n",
        kData / "rigs/x.yaml");
    ADD_FAILURE() << "a non-orthonormal rotation was accepted";
  } catch (const hal::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("camera.T_camera_lidar"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace zeus::sim_world
