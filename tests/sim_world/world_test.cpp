// Actors, triggers and traffic lights over time; the town's furniture in the scene.
#include "zeus/sim_world/world.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace zeus::sim_world {
namespace {

World town() {
  return World(load_map(std::filesystem::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data/town.osm"));
}

TEST(SimWorld, PedestrianCrossesAtWalkingSpeed) {
  World world = town();
  world.add_actor(Actor::pedestrian("crossing", {{60, -6}, {60, 6}}));
  EXPECT_NEAR(world.actor_state(0, 0).position.y, -6, 1e-12);
  const ActorState s = world.actor_state(0, 5);
  EXPECT_NEAR(s.position.y, -6 + 1.4 * 5, 1e-12);
  EXPECT_NEAR(s.velocity.y, 1.4, 1e-12);
  // At the far kerb it stops.
  EXPECT_NEAR(world.actor_state(0, 60).position.y, 6, 1e-12);
  EXPECT_EQ(world.actor_state(0, 60).velocity.y, 0);
}

TEST(SimWorld, DeerBoltsOnlyOnceTheCarIsWithinTenMetres) {
  World world = town();
  world.add_actor(Actor::deer("deer", {{100, -8}, {100, 8}}, 6.0, 10.0));
  for (double t = 0; t < 10; t += 0.1) {
    const double car_x = 80 + t * 2;  // reaches x = 92 (8 m from the deer's axis) at t = 6
    world.update(t, Pose::planar(car_x, -1.75, 0));
  }
  ASSERT_TRUE(world.triggered_at(0).has_value());
  const double fired = *world.triggered_at(0);
  // Distance from (80 + 2t, -1.75) to (100, -8) is 10 m at t ~ 5.97.
  EXPECT_NEAR(fired, 6.0, 0.1);
  EXPECT_NEAR(world.actor_state(0, fired - 1).position.y, -8, 1e-12);
  EXPECT_NEAR(world.actor_state(0, fired + 1).position.y, -2, 1e-9);
}

TEST(SimWorld, CarFollowsItsLaneAtItsSpeed) {
  World world = town();
  const Lane& lane = world.map().road(101)->lane_centrelines[0];
  world.add_actor(Actor::car("lead", lane.centre, 8.0));
  const ActorState s = world.actor_state(0, 10);
  EXPECT_NEAR(s.position.x, -200 + 80, 0.05);
  EXPECT_NEAR(s.position.y, -1.75, 0.05);
  EXPECT_NEAR(s.yaw, 0, 1e-3);
}

TEST(SimWorld, TimedLightsCycleAndCrossStreetsAlternate) {
  const Map map = town().map();
  const TrafficLightSpec* king = nullptr;
  const TrafficLightSpec* queen = nullptr;
  const TrafficLightSpec* flashing = nullptr;
  for (const TrafficLightSpec& l : map.lights) {
    if (l.node_id == 2) king = &l;
    if (l.node_id == 15) queen = &l;
    if (l.node_id == 24) flashing = &l;
  }
  ASSERT_TRUE(king && queen && flashing);
  EXPECT_EQ(light_colour(*king, 0), LightColour::kGreen);
  EXPECT_EQ(light_colour(*king, 21), LightColour::kYellow);
  EXPECT_EQ(light_colour(*king, 30), LightColour::kRed);
  EXPECT_EQ(light_colour(*king, 48), LightColour::kGreen);
  for (double t = 0; t < 96; t += 0.25)
    EXPECT_FALSE(light_colour(*king, t) != LightColour::kRed &&
                 light_colour(*queen, t) != LightColour::kRed)
        << "both streets may go at t = " << t;
  EXPECT_EQ(light_colour(*flashing, 0.2), LightColour::kRed);
  EXPECT_EQ(light_colour(*flashing, 0.7), LightColour::kDark);
}

TEST(SimWorld, SceneCarriesFurnitureActorsAndLitLamps) {
  World world = town();
  world.park_car({55, -35}, 0);
  world.add_actor(Actor::pedestrian("p", {{60, -6}}));
  const Scene scene = world.scene(0);
  EXPECT_GT(scene.markings.size(), 50u);
  // Poles of 4 stop signs and 8 signal heads, plus the pedestrian.
  EXPECT_EQ(scene.cylinders.size(), 4u + 8u + 1u);
  int green_lamps = 0;
  for (const Box& b : scene.boxes)
    if (b.material.bgr == materials::kLampGreen.bgr) ++green_lamps;
  EXPECT_EQ(green_lamps, 2);  // King's two heads; Queen's are red, Spadina's flash red/yellow
}

}  // namespace
}  // namespace zeus::sim_world
