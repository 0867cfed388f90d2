// The tracker's rules (association, trial period, lazy deletion, smoothing, prediction) and its
// accuracy on synthetic sequences modelled on UofTPed50: a pedestrian walking across the car's
// path at 5, 10, ..., 35 m, seen at 10 Hz as noisy cluster centroids with misses and clutter.
#include "zeus/reference/tracking/tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace zeus::reference {
namespace {

Detection pedestrian_at(double x, double y) {
  Detection d;
  d.position = {x, y, 0.9};
  d.size = {0.5, 0.5, 1.75};
  d.object_class = ObjectClass::kPedestrian;
  return d;
}

TEST(Tracker, ConfirmsAfterTheTrialHitsAndNotBefore) {
  Tracker tracker({});
  tracker.update(0.0, {pedestrian_at(10, 0)});
  tracker.update(0.1, {pedestrian_at(10, 0.1)});
  EXPECT_TRUE(tracker.confirmed().empty());
  tracker.update(0.2, {pedestrian_at(10, 0.2)});
  ASSERT_EQ(tracker.confirmed().size(), 1u);
  EXPECT_EQ(tracker.tracks().size(), 1u);
}

// A deer that stood for 2 s bolts at 6 m/s (0.6 m a frame): its track follows it, one id
// throughout, and knows its speed within half a second.
TEST(Tracker, AnAnimalThatBoltsKeepsItsTrack) {
  Tracker tracker({});
  Detection deer;
  deer.size = {1.6, 0.4, 1.3};
  deer.object_class = ObjectClass::kAnimal;
  double x = -5;
  for (int i = 0; i <= 40; ++i) {
    const double t = 0.1 * i;
    if (t > 2.0) x += 0.6;
    deer.position = {x, 10, 0.6};
    tracker.update(t, {deer});
    ASSERT_EQ(tracker.tracks().size(), 1u) << t;
    if (t > 2.45) {
      EXPECT_NEAR(tracker.tracks()[0].velocity().x(), 6, 1.5) << t;
    }
  }
  EXPECT_EQ(tracker.tracks()[0].id, 1u);
}

// The class follows the latest classified detection: far away a pole's top is where a head
// could be; near, it is seen to be taller.
TEST(Tracker, TheClassIsTheLatestClassifiedDetections) {
  Tracker tracker({});
  Detection d = pedestrian_at(10, 0);
  tracker.update(0.0, {d});
  d.object_class = ObjectClass::kUnknown;
  tracker.update(0.1, {d});
  EXPECT_EQ(tracker.tracks()[0].object_class, ObjectClass::kPedestrian);
  d.object_class = ObjectClass::kAnimal;
  tracker.update(0.2, {d});
  EXPECT_EQ(tracker.tracks()[0].object_class, ObjectClass::kAnimal);
}

TEST(Tracker, TentativeTrackSeenOnceDiesAfterItsTrial) {
  Tracker tracker({});
  tracker.update(0.0, {pedestrian_at(10, 0)});
  tracker.update(0.3, {});
  EXPECT_EQ(tracker.tracks().size(), 1u);  // still inside the trial period
  tracker.update(0.6, {});
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(Tracker, ConfirmedTrackCoastsThenIsDroppedLazily) {
  Tracker tracker({});
  for (int i = 0; i < 5; ++i) tracker.update(0.1 * i, {pedestrian_at(10, 0.14 * i)});
  ASSERT_EQ(tracker.confirmed().size(), 1u);
  tracker.update(1.2, {});  // 0.8 s unseen: coasting
  ASSERT_EQ(tracker.confirmed().size(), 1u);
  EXPECT_GT(tracker.confirmed()[0].position().y(), 0.56 + 0.5);  // moved on at ~1.4 m/s
  tracker.update(1.5, {});  // 1.1 s unseen: dropped at this update
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(Tracker, GreedyAssociationTakesTheNearestPairFirst) {
  Tracker tracker({});
  for (int i = 0; i < 3; ++i)
    tracker.update(0.1 * i, {pedestrian_at(10, 0), pedestrian_at(10, 0.9)});
  ASSERT_EQ(tracker.confirmed().size(), 2u);
  const std::uint64_t low = tracker.tracks()[0].id;
  // Both detections move 0.3 m up: the lower track still takes the lower detection.
  tracker.update(0.3, {pedestrian_at(10, 1.2), pedestrian_at(10, 0.3)});
  for (const Track& t : tracker.tracks()) {
    if (t.id == low) {
      EXPECT_LT(t.position().y(), 0.6);
    }
  }
  EXPECT_EQ(tracker.tracks().size(), 2u);
}

TEST(Tracker, DetectionOutsideTheGateStartsANewTrack) {
  Tracker tracker({});
  for (int i = 0; i < 3; ++i) tracker.update(0.1 * i, {pedestrian_at(10, 0)});
  tracker.update(0.3, {pedestrian_at(10, 0.8)});  // beyond the 0.5 m pedestrian gate
  EXPECT_EQ(tracker.tracks().size(), 2u);
}

TEST(Tracker, SizeAndConfidenceAreSmoothed) {
  TrackerConfig c;
  c.size_alpha = 0.5;
  Tracker tracker(c);
  Detection d = pedestrian_at(10, 0);
  tracker.update(0, {d});
  d.size = {1.5, 0.5, 1.75};
  d.confidence = 0.0;
  tracker.update(0.1, {d});
  EXPECT_NEAR(tracker.tracks()[0].size[0].value, 1.0, 1e-12);
  EXPECT_NEAR(tracker.tracks()[0].confidence.value, 1 - c.confidence_alpha, 1e-12);
}

TEST(Tracker, PredictionContinuesTheVelocity) {
  Tracker tracker({});
  for (int i = 0; i < 20; ++i) tracker.update(0.1 * i, {pedestrian_at(10 + 0.1 * i, 0)});
  const Track t = tracker.confirmed().at(0);
  const auto future = predict_positions(t, t.time, 20, 0.1);
  ASSERT_EQ(future.size(), 20u);
  EXPECT_NEAR(future.back().x(), t.position().x() + 2.0, 0.05);
  EXPECT_NEAR(future.back().y(), 0, 0.05);
}

// UofTPed50-like: a pedestrian (0.5 m wide, 1.75 m tall) walks laterally across the road at
// 1.4 m/s, `range` ahead of a VLP-16 (2 deg between rows, 0.2 deg between firings, 3 cm range
// noise). The centroid of the n = rows x columns returns on the person scatters by the spread of
// the points over the width (w^2 / 12n), the quantisation of where the columns fall (one column
// spacing, uniform) and the range noise; the detector misses more often when few rows hit
// (10% at 5 m, up to 30%), and one clutter detection in 10 frames appears within 3 m.
double centroid_sigma(double range) {
  const double deg = 3.14159265358979 / 180;
  const double rows = std::max(1.0, 1.75 / (range * 2 * deg));
  const double columns = std::max(1.0, 0.5 / (range * 0.2 * deg));
  const double spacing = range * 0.2 * deg;
  return std::sqrt(0.25 / (12 * rows * columns) + spacing * spacing / 12 + 0.03 * 0.03);
}

struct SequenceError {
  double position_rmse = 0, velocity_rmse = 0;
};

SequenceError run_sequence(double range, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit;
  std::uniform_real_distribution<double> uniform;
  const double sigma = centroid_sigma(range);
  const double miss = std::min(0.3, 0.10 + 0.2 / std::max(1.0, 1.75 / (range * 0.0349)));
  TrackerConfig config;
  config.measurement_xy = sigma;
  Tracker tracker(config);
  const double speed = 1.4, dt = 0.1;
  double sum_p = 0, sum_v = 0;
  int n = 0;
  for (int i = 0; i < 80; ++i) {
    const double t = i * dt;
    const double y = -5.6 + speed * t;
    std::vector<Detection> detections;
    if (uniform(rng) > miss)
      detections.push_back(pedestrian_at(range + sigma * unit(rng), y + sigma * unit(rng)));
    if (uniform(rng) < 0.1)
      detections.push_back(
          pedestrian_at(range + 3 * (uniform(rng) - 0.5) * 2, y + 3 * (uniform(rng) - 0.5) * 2));
    tracker.update(t, detections);
    // Score the confirmed track nearest the truth, once it has had a second to converge.
    if (t < 1.0) continue;
    const Track* best = nullptr;
    for (const Track& tr : tracker.tracks())
      if (tr.confirmed &&
          (!best || (tr.position().head<2>() - Eigen::Vector2d(range, y)).norm() <
                        (best->position().head<2>() - Eigen::Vector2d(range, y)).norm()))
        best = &tr;
    if (!best) continue;
    sum_p += (best->position().head<2>() - Eigen::Vector2d(range, y)).squaredNorm();
    sum_v += (best->velocity() - Eigen::Vector2d(0, speed)).squaredNorm();
    ++n;
  }
  EXPECT_GT(n, 60) << "the pedestrian was tracked for too few frames at " << range << " m";
  return {std::sqrt(sum_p / std::max(n, 1)), std::sqrt(sum_v / std::max(n, 1))};
}

TEST(TrackerUofTPed50Like, RmseAtLeastAsGoodAsThePaper) {
  // aUToTrack's table: position 0.14 m at 5 m ... 0.37 m at 35 m, velocity 0.20 ... 0.55 m/s
  // (interpolated linearly in between).
  for (int r = 5; r <= 35; r += 5) {
    const double bound_p = 0.14 + (0.37 - 0.14) * (r - 5) / 30.0;
    const double bound_v = 0.20 + (0.55 - 0.20) * (r - 5) / 30.0;
    double p = 0, v = 0;
    const int runs = 20;
    for (int k = 0; k < runs; ++k) {
      const SequenceError e =
          run_sequence(r, 1000u * static_cast<std::uint32_t>(r) + static_cast<std::uint32_t>(k));
      p += e.position_rmse * e.position_rmse;
      v += e.velocity_rmse * e.velocity_rmse;
    }
    p = std::sqrt(p / runs);
    v = std::sqrt(v / runs);
    EXPECT_LE(p, bound_p) << r << " m";
    EXPECT_LE(v, bound_v) << r << " m";
    RecordProperty("position_rmse_" + std::to_string(r) + "m", std::to_string(p));
    RecordProperty("velocity_rmse_" + std::to_string(r) + "m", std::to_string(v));
    std::printf(
        "range %2d m: position RMSE %.3f m (paper %.2f), velocity RMSE %.3f m/s (paper %.2f)\n", r,
        p, bound_p, v, bound_v);
  }
}

}  // namespace
}  // namespace zeus::reference
