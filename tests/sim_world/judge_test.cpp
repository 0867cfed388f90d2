// The judge against drives whose verdict is known by construction: samples are made here, so
// every count below follows from the geometry of the town map and the sample times.
#include "zeus/sim_world/judge.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace zeus::sim_world {
namespace {

const std::filesystem::path kTown =
    std::filesystem::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data/town.osm";

Scenario plain() {
  Scenario s;
  s.map_path = kTown;
  return s;
}

// Drives King Street eastbound (y = -1.75) with speed v(t) from x0, sampled at 100 Hz.
struct Drive {
  Drive(Judge& j, double x0) : judge(j), x(x0) {}
  Judge& judge;
  double t = 0, x = 0, y = -1.75, yaw = 0;
  std::vector<LightColour> lights;
  std::vector<JudgedActor> actors;
  void step(double v, double dt = 0.01) {
    t += dt;
    x += v * std::cos(yaw) * dt;
    y += v * std::sin(yaw) * dt;
    JudgeSample s;
    s.t_s = t;
    s.position = {x, y};
    s.yaw = yaw;
    s.speed_mps = v;
    s.actors = actors;
    s.lights = lights;
    judge.observe(s);
  }
};

TEST(SimWorldJudge, KeepingTheLaneCountsNoCrossingDriftingOutCountsOne) {
  const Map map = load_map(kTown);
  Judge judge(map, plain());
  Drive d(judge, 20);
  for (int i = 0; i < 300; ++i) d.step(5);  // x 20 -> 35 in the lane centre
  EXPECT_EQ(judge.result().lane_crossings, 0);
  // Drift 1 m left: |offset| + 0.9 > 1.75 once the car is 0.85 m off centre.
  for (int i = 0; i < 100; ++i) d.y += 0.01, d.step(5);
  for (int i = 0; i < 100; ++i) d.step(5);
  EXPECT_EQ(judge.result().lane_crossings, 1);
  EXPECT_NEAR(judge.result().out_of_lane_s, 1.0 + 0.15, 0.02);
}

TEST(SimWorldJudge, LaneOffsetIsTheRmsAndMaxDistanceFromTheLaneCentre) {
  const Map map = load_map(kTown);
  Judge judge(map, plain());
  Drive d(judge, 20);
  d.y = -1.75 + 0.10;
  for (int i = 0; i < 200; ++i) d.step(5);  // 2 s 10 cm left of the centre
  d.y = -1.75 - 0.20;
  for (int i = 0; i < 200; ++i) d.step(5);  // 2 s 20 cm right of it
  EXPECT_NEAR(judge.result().lane_offset_rms_m, std::sqrt((0.01 + 0.04) / 2), 0.002);
  EXPECT_NEAR(judge.result().lane_offset_max_m, 0.20, 0.002);  // the map's lane: -1.75 to 2 mm
  EXPECT_NEAR(judge.result().lane_offset_judged_s, 4.0, 0.02);
  EXPECT_NE(to_json(judge.result()).find("\"lane_offset\""), std::string::npos);
}

TEST(SimWorldJudge, StopDistanceIsTheFrontBumpersBeforeTheLine) {
  const Map map = load_map(kTown);
  Judge judge(map, plain());
  // The stop sign at node 5 is at x = -12 for eastbound traffic; the front bumper is 3.7 m
  // ahead of the reference point. Stop with the bumper 1.5 m before the line, then go on.
  Drive d(judge, -40);
  while (d.x + 3.7 < -12 - 1.5 - 0.05) d.step(5);
  d.x = -12 - 1.5 - 3.7;
  for (int i = 0; i < 200; ++i) d.step(0);
  for (int i = 0; i < 300; ++i) d.step(3);
  const JudgeResult& r = judge.result();
  ASSERT_EQ(r.stops.size(), 1u);
  EXPECT_EQ(r.stops[0].node, 5);
  EXPECT_TRUE(r.stops[0].stopped);
  EXPECT_NEAR(r.stops[0].distance_m, 1.5, 0.01);  // the node is at x = -12 to the mm
  EXPECT_EQ(r.stop_signs_run, 0);
}

TEST(SimWorldJudge, RollingThroughAStopSignIsRun) {
  const Map map = load_map(kTown);
  Judge judge(map, plain());
  Drive d(judge, -40);
  for (int i = 0; i < 800; ++i) d.step(5);
  EXPECT_EQ(judge.result().stop_signs_run, 1);
  ASSERT_EQ(judge.result().stops.size(), 1u);
  EXPECT_FALSE(judge.result().stops[0].stopped);
}

TEST(SimWorldJudge, CrossingOnRedIsARedLightRunOnGreenItIsNot) {
  const Map map = load_map(kTown);
  std::size_t king = map.lights.size();
  for (std::size_t i = 0; i < map.lights.size(); ++i)
    if (map.lights[i].node_id == 2) king = i;
  ASSERT_LT(king, map.lights.size());
  for (const LightColour colour : {LightColour::kRed, LightColour::kGreen}) {
    Judge judge(map, plain());
    Drive d(judge, -140);
    d.lights.assign(map.lights.size(), LightColour::kGreen);
    d.lights[king] = colour;
    for (int i = 0; i < 600; ++i) d.step(8);  // past x = -112
    EXPECT_EQ(judge.result().red_lights_run, colour == LightColour::kRed ? 1 : 0);
  }
}

TEST(SimWorldJudge, APedestrianAheadTooCloseToStopForIsNotYieldedTo) {
  const Map map = load_map(kTown);
  Judge judge(map, plain());
  Drive d(judge, 30);
  d.actors.push_back({"walker", JudgedKind::kPedestrian, {50, -1.5}, 0, {}, {0.25, 0.25}, true});
  // At 10 m/s the stopping distance at 5 m/s^2 is 10 m: the pedestrian at x = 50 is inside it
  // once the bumper is 9 m away (yield distance 10 m).
  for (int i = 0; i < 100; ++i) d.step(10);
  EXPECT_EQ(judge.result().pedestrians_not_yielded, 1);
  // The car hits them too (no braking here).
  for (int i = 0; i < 100; ++i) d.step(10);
  EXPECT_EQ(judge.result().collisions, 1);
}

TEST(SimWorldJudge, SlowingForAPedestrianIsYielding) {
  const Map map = load_map(kTown);
  Judge judge(map, plain());
  Drive d(judge, 20);
  d.actors.push_back({"walker", JudgedKind::kPedestrian, {50, -1.5}, 0, {}, {0.25, 0.25}, true});
  double v = 8;
  while (v > 0) {
    const double gap = 50 - (d.x + 3.7) - 3.0;  // stop 3 m short, at 3.2 m/s^2 or less
    v = gap > 0 ? std::min(v, std::sqrt(2 * 3.2 * gap)) : 0;
    d.step(v);
  }
  EXPECT_EQ(judge.result().pedestrians_not_yielded, 0);
  EXPECT_EQ(judge.result().collisions, 0);
  EXPECT_EQ(judge.result().decel_violations, 0);
}

TEST(SimWorldJudge, SpeedOverTheZoneLimitAndHardBrakingAreViolations) {
  const Map map = load_map(kTown);
  Judge judge(map, plain());
  // x 130..: King Street is posted 19.7 mph = 8.806 m/s there.
  Drive d(judge, 130);
  for (int i = 0; i < 200; ++i) d.step(10);
  EXPECT_EQ(judge.result().speeding_episodes, 1);
  EXPECT_NEAR(judge.result().max_over_limit_mps, 10 - 19.7 * 0.44704, 1e-6);
  EXPECT_NEAR(judge.result().speeding_s, 2.0, 0.02);
  // 8 m/s^2 braking over 1 s: deceleration over 5 m/s^2, and the jerk of its onset.
  for (int i = 0; i < 100; ++i) d.step(10 - 0.08 * (i + 1));
  const JudgeResult& r = judge.result();
  EXPECT_EQ(r.decel_violations, 1);
  EXPECT_NEAR(r.max_decel_mps2, 8, 0.01);
  EXPECT_GE(r.jerk_violations, 1);
}

TEST(SimWorldJudge, JsonIsTheSameTextForTheSameDrive) {
  const Map map = load_map(kTown);
  std::string texts[2];
  for (std::string& text : texts) {
    Judge judge(map, plain());
    Drive d(judge, -40);
    for (int i = 0; i < 1000; ++i) d.step(5 + std::sin(i * 0.01));
    text = to_json(judge.result());
  }
  EXPECT_EQ(texts[0], texts[1]);
  EXPECT_NE(texts[0].find("\"stop_signs_run\": 1"), std::string::npos) << texts[0];
  EXPECT_NE(summary_table(Judge(map, plain()).result()).find("collisions"), std::string::npos);
}

// A supervisor reads the verdict back from its JSON: the same text again, the same table, and a
// damaged file is named by the field.
TEST(SimWorldJudge, JsonReadsBackToTheSameVerdict) {
  const Map map = load_map(kTown);
  Judge judge(map, plain());
  Drive d(judge, -40);
  for (int i = 0; i < 1000; ++i) d.step(5 + std::sin(i * 0.01));
  const std::string text = to_json(judge.result());
  ASSERT_FALSE(judge.result().stops.empty());
  const auto back = judge_from_json(text);
  ASSERT_TRUE(back.ok()) << back.error_message();
  EXPECT_EQ(to_json(*back), text);
  EXPECT_EQ(summary_table(*back), summary_table(judge.result()));

  std::string damaged = text;
  const std::string field = "\"collisions\": 0";
  damaged.replace(damaged.find(field), field.size(), "\"collisions\": \"no\"");
  const auto bad = judge_from_json(damaged);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error_message(), "judge JSON: counts.collisions: not a number (\"no\")");
  EXPECT_EQ(judge_from_json("[1]").error_message(), "judge JSON: not a JSON object");
}

}  // namespace
}  // namespace zeus::sim_world
