// The mission the process starts from (the shipped scenarios' routes and the stop lines on
// them) and the signal read from camera images the world simulator's renderer makes.
#include "zeus/reference/process/mission.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "zeus/sim_world/camera_renderer.hpp"
#include "zeus/sim_world/world.hpp"

namespace zeus::reference::process {
namespace {

const std::filesystem::path kScenarios =
    std::filesystem::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data/scenarios";

TEST(Mission, TheStopLinesOnTheRouteAreThoseOfItsDirection) {
  const Mission m = load_mission(kScenarios / "lane_keeping_stop_signs.yaml", std::nullopt);
  EXPECT_NEAR(m.path.length(), 280, 2);
  // Northbound on College Street: the all-way stop south of King Street (node 19) only; node
  // 20 stops southbound traffic.
  ASSERT_EQ(m.stops.size(), 1u);
  EXPECT_EQ(m.stops[0].node, 19);
  EXPECT_EQ(m.stops[0].control, sim_world::StopControl::kStopSign);
  const auto at = m.path.at(m.stops[0].s_line);
  EXPECT_NEAR(at.y, -12, 0.6);
}

TEST(Mission, EveryShippedScenarioHasARoute) {
  for (const char* name : {"default", "lane_keeping_stop_signs", "static_obstacle", "traffic_light",
                           "pedestrian_crosswalk", "speed_zone", "deer"}) {
    SCOPED_TRACE(name);
    const Mission m = load_mission(kScenarios / (std::string(name) + ".yaml"), std::nullopt);
    EXPECT_GT(m.path.length(), 50);
  }
}

TEST(Mission, TheSignalIsReadFromTheCameraAtTheLampsTheMapPlaces) {
  const Mission m = load_mission(kScenarios / "traffic_light.yaml", std::nullopt);
  ASSERT_FALSE(m.stops.empty());
  const PathStop& stop = m.stops.front();
  ASSERT_TRUE(stop.light);
  const auto& light = m.map.lights[*stop.light];
  sim_world::World world(m.map);
  sim_world::CameraRenderer camera(m.rig.camera.rig);
  // The scenario's plan for node 2: green 0-10 s, yellow 10-13 s, red 13-28 s.
  const struct {
    double t;
    sim_world::LightColour expected;
  } cases[] = {{5, sim_world::LightColour::kGreen},
               {11, sim_world::LightColour::kYellow},
               {20, sim_world::LightColour::kRed}};
  for (double distance : {15.0, 30.0}) {
    const auto at = m.path.at(stop.s_line - distance);
    for (const auto& c : cases) {
      SCOPED_TRACE(testing::Message() << "t " << c.t << " s, " << distance << " m before");
      const cv::Mat image =
          camera.render(world.scene(c.t), sim_world::Pose::planar(at.x, at.y, at.heading), 1);
      const LightReading reading = read_light(image, m.rig, light, at.x, at.y, at.heading);
      EXPECT_TRUE(reading.in_view);
      EXPECT_EQ(reading.colour, c.expected);
    }
  }
  // At the line the head is above the camera's view.
  const auto at_line = m.path.at(stop.s_line - 3.85);
  const cv::Mat image = camera.render(
      world.scene(20), sim_world::Pose::planar(at_line.x, at_line.y, at_line.heading), 1);
  EXPECT_FALSE(read_light(image, m.rig, light, at_line.x, at_line.y, at_line.heading).in_view);
}

TEST(LightHistory, OutOfViewThePlanCarriesThePhaseOnAndFlashingIsTheDutyCycle) {
  sim_world::TrafficLightSpec plan;
  plan.green_s = 10, plan.yellow_s = 3, plan.red_s = 15;
  LightHistory h;
  using M = LightHistory::Meaning;
  EXPECT_EQ(h.meaning(0, plan), M::kUnknown);
  h.add(9.5, {sim_world::LightColour::kGreen, true});
  EXPECT_EQ(h.meaning(9.6, plan), M::kGo);
  h.add(10.0, {sim_world::LightColour::kYellow, true});  // the change is seen: yellow from 10 s
  EXPECT_EQ(h.meaning(10.1, plan), M::kStop);
  EXPECT_EQ(h.meaning(20.0, plan), M::kStop);  // red by the plan
  EXPECT_EQ(h.meaning(28.5, plan), M::kGo);    // green again at 28 s
  // A lamp lit the first half of each second, read 10 times a second.
  LightHistory flashing;
  for (int k = 0; k <= 14; ++k)
    flashing.add(k * 0.1,
                 {k % 10 < 5 ? sim_world::LightColour::kRed : sim_world::LightColour::kDark, true});
  EXPECT_EQ(flashing.meaning(1.4, plan), M::kFlashingRed);
  // A timed signal's change seen once is not flashing.
  LightHistory timed;
  for (int k = 0; k < 10; ++k)
    timed.add(k * 0.1,
              {k < 5 ? sim_world::LightColour::kYellow : sim_world::LightColour::kRed, true});
  EXPECT_EQ(timed.meaning(0.95, plan), M::kStop);
}

}  // namespace
}  // namespace zeus::reference::process
