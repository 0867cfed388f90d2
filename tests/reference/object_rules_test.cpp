// What objects ask of the velocity plan: people waiting at a crosswalk, people and animals
// predicted into the car's corridor, and the slow zones near them.
#include "zeus/reference/process/object_rules.hpp"

#include <gtest/gtest.h>

namespace zeus::reference::process {
namespace {

// An eastbound lane at y = -1.75 and a crosswalk across the road at x = 60.
struct Street {
  Path path{{{0, -1.75}, {200, -1.75}}};
  std::vector<sim_world::Crosswalk> crosswalks{{8, 1, {60, 0}, {1, 0}, 7, 3}};
};

Track track(std::uint64_t id, ObjectClass c, Eigen::Vector2d at, Eigen::Vector2d velocity) {
  Track t;
  t.id = id;
  t.object_class = c;
  t.state << at.x(), at.y(), 0.9, velocity.x(), velocity.y();
  t.confirmed = true;
  return t;
}

VelocityPlanInput car_at(double s, double speed, double now = 0) {
  VelocityPlanInput in;
  in.s = s, in.speed = speed, in.now = now, in.path_length = 200;
  return in;
}

TEST(ObjectRules, APersonStandingAtTheCrosswalkIsWaitingToCross) {
  const Street street;
  ObjectRules rules({}, street.path, street.crosswalks);
  auto in = car_at(20, 3);
  rules.apply({}, 0, {track(5, ObjectClass::kPedestrian, {61.5, 5.5}, {0, 0})}, in);
  ASSERT_EQ(in.pedestrians.size(), 1u);
  EXPECT_FALSE(in.pedestrians[0].moving);
  EXPECT_NEAR(in.pedestrians[0].s, 58.5 - 3.7, 1e-6);  // the crosswalk's near edge, for the front
  // The slow zone near a person: 3 m/s from 15 m before them.
  ASSERT_EQ(in.limits.size(), 1u);
  EXPECT_DOUBLE_EQ(in.limits[0].limit, 3.0);
  EXPECT_NEAR(in.limits[0].s_begin, 61.5 - 3.7 - 15, 1e-6);
}

TEST(ObjectRules, OneWhoHasCrossedTheRoadIsNotWaiting) {
  const Street street;
  ObjectRules rules({}, street.path, street.crosswalks);
  auto in = car_at(40, 0);
  rules.apply({}, 0, {track(5, ObjectClass::kPedestrian, {59, 2}, {0, 1.4})}, in);
  in = car_at(40, 0, 3);
  rules.apply({}, 3, {track(5, ObjectClass::kPedestrian, {59, 6}, {0, 0})}, in);
  EXPECT_TRUE(in.pedestrians.empty());
  // Someone else standing at the same curb still is.
  rules.apply({}, 3, {track(6, ObjectClass::kPedestrian, {61.5, 5.5}, {0, 0})}, in);
  EXPECT_EQ(in.pedestrians.size(), 1u);
}

TEST(ObjectRules, TooLateToStopComfortablyForOneWaitingTheCarPassesSlowly) {
  const Street street;
  ObjectRules rules({}, street.path, street.crosswalks);
  auto in = car_at(45, 6);  // the front 9.8 m before the crosswalk at 6 m/s
  rules.apply({}, 0, {track(5, ObjectClass::kPedestrian, {61.5, 5.5}, {0, 0})}, in);
  EXPECT_TRUE(in.pedestrians.empty());
  EXPECT_FALSE(in.limits.empty());
}

TEST(ObjectRules, AnAnimalBoltingTowardsTheCorridorIsAnUrgentStop) {
  const Street street;
  ObjectRules rules({}, street.path, street.crosswalks);
  // A deer 6.75 m left of the lane, 3.5 m ahead of the car's front.
  const Track deer = track(9, ObjectClass::kAnimal, {100 + 3.7 + 3.5, 5}, {0, 0});
  auto in = car_at(100, 2);
  rules.apply({}, 0, {deer}, in);
  EXPECT_TRUE(in.pedestrians.empty());  // standing beside the road: the slow zone only
  ASSERT_EQ(in.limits.size(), 1u);
  EXPECT_DOUBLE_EQ(in.limits[0].limit, 2.0);
  EXPECT_FALSE(rules.urgent());
  Track running = deer;
  running.state[4] = -6;  // across the road at 6 m/s
  in = car_at(100, 2);
  rules.apply({}, 0, {running}, in);
  ASSERT_EQ(in.pedestrians.size(), 1u);
  EXPECT_TRUE(in.pedestrians[0].moving);
  EXPECT_TRUE(rules.urgent());
  // Far ahead, the same is a comfortable stop.
  running.state[0] = 160;
  in = car_at(100, 2);
  rules.apply({}, 0, {running}, in);
  EXPECT_EQ(in.pedestrians.size(), 1u);
  EXPECT_FALSE(rules.urgent());
}

TEST(ObjectRules, AThingInTheCorridorStopsTheCarBeforeIt) {
  const Street street;
  ObjectRules rules({}, street.path, street.crosswalks);
  auto in = car_at(0, 5);
  rules.apply({{30, 0.2, 0.5, 1.0, ObjectClass::kUnknown}}, 0, {}, in);
  ASSERT_EQ(in.stops.size(), 1u);
  EXPECT_NEAR(in.stops[0].s, 30 - 3.7 - 2.5, 1e-6);
  EXPECT_TRUE(in.limits.empty());
  // Remembered for a second, then forgotten.
  in = car_at(0, 5, 0.9);
  rules.apply({}, 0, {}, in);
  EXPECT_EQ(in.stops.size(), 1u);
  in = car_at(0, 5, 1.1);
  rules.apply({}, 0, {}, in);
  EXPECT_TRUE(in.stops.empty());
}

}  // namespace
}  // namespace zeus::reference::process
