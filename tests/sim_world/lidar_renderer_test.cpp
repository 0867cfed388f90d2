// LIDAR ray casting against analytic geometry: ranges on a plane, a box and a cylinder match
// within the configured noise; a drive past a box puts it where the car's pose says.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "lidar_test_util.hpp"
#include "zeus/sim_world/world.hpp"

namespace zeus::sim_world {
namespace {

using test::sweep;
using test::WorldPoint;

constexpr double kHeight = 1.8;

LidarRig vlp16(double sigma = 0.02, double dropout = 0.0) {
  LidarRig rig;
  rig.model = lidar::Model::kVlp16;
  rig.calibration = lidar::builtin_calibration(lidar::Model::kVlp16);
  rig.vehicle_from_lidar = Pose::from_xyz_rpy({0, 0, kHeight}, 0, 0, 0);
  rig.noise = {sigma, dropout};
  return rig;
}

PoseAtTime standing() {
  return [](std::int64_t) { return Pose{}; };
}

struct Stats {
  double mean = 0, sd = 0;
  std::size_t n = 0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  s.n = v.size();
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(std::max<std::size_t>(v.size(), 1));
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / static_cast<double>(std::max<std::size_t>(v.size(), 2)));
  return s;
}

double range(const lidar::LidarPoint& p) {
  return std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
}

TEST(SimWorldLidar, GroundRangesMatchTheBeamElevationsWithinTheNoise) {
  const Scene scene;  // the ground alone
  const GridCaster caster(scene);
  const LidarRenderer renderer(vlp16());
  const auto points = sweep(renderer, caster, standing(), 0);
  const auto& lasers = renderer.rig().calibration.lasers;
  std::vector<double> errors;
  for (const WorldPoint& p : points) {
    const double elevation = lasers[p.sensor.laser_id].vert_correction_rad;
    ASSERT_LT(elevation, 0) << "a rising beam cannot hit the ground";
    // The beam starts off the optical centre by the laser's vertical offset (VLP-16 manual),
    // perpendicular to the beam: it travels `along` to the ground.
    const double offset = lasers[p.sensor.laser_id].vert_offset_m;
    const double along = (kHeight + offset * std::cos(elevation)) / std::sin(-elevation);
    errors.push_back(range(p.sensor) - std::hypot(along, offset));
  }
  // 8 downward lasers x ~900 firings each per revolution.
  EXPECT_GT(points.size(), 8u * 850u);
  const Stats s = stats(errors);
  EXPECT_NEAR(s.mean, 0.0, 0.003);
  EXPECT_NEAR(s.sd, 0.02, 0.003);
}

TEST(SimWorldLidar, NoiseFreeRangesAreExactToTheQuantisation) {
  const Scene scene;
  const BruteForceCaster caster(scene);
  const LidarRenderer renderer(vlp16(0.0));
  for (const WorldPoint& p : sweep(renderer, caster, standing(), 0))
    ASSERT_NEAR(p.world.z, 0.0, 0.0015) << "laser " << int(p.sensor.laser_id);
}

TEST(SimWorldLidar, BoxFaceAndCylinderSurfaceWithinTheNoise) {
  Scene scene;
  Box box;
  box.pose = Pose::from_xyz_rpy({10, 0, 1.5}, 0, 0, 0);
  box.half_extent = {1, 3, 1.5};  // front face at x = 9
  scene.boxes.push_back(box);
  scene.cylinders.push_back({{5, 5}, 0.3, 0, 4, materials::kMetal});
  const GridCaster caster(scene);
  const LidarRenderer renderer(vlp16());
  std::vector<double> face, radial;
  for (const WorldPoint& p : sweep(renderer, caster, standing(), 0)) {
    if (p.world.z < 0.15) continue;  // the ground
    const double r = std::hypot(p.world.x - 5, p.world.y - 5);
    if (r < 1.0) {
      radial.push_back(r - 0.3);
    } else if (std::fabs(p.world.y) <= 3.05 && p.world.x > 0) {
      face.push_back(p.world.x - 9);
    } else if (p.world.x > 0 && p.world.x < 20 && std::fabs(p.world.y) < 20) {
      ADD_FAILURE() << "a return off every surface at " << p.world.x << ", " << p.world.y << ", "
                    << p.world.z;
    }
  }
  const Stats f = stats(face), c = stats(radial);
  EXPECT_GT(f.n, 500u);
  EXPECT_NEAR(f.mean, 0.0, 0.004);
  EXPECT_LT(f.sd, 0.025);
  EXPECT_GT(f.sd, 0.012);
  for (double e : face) EXPECT_LT(std::fabs(e), 0.1);
  EXPECT_GT(c.n, 20u);
  EXPECT_NEAR(c.mean, 0.0, 0.01);
  for (double e : radial) EXPECT_LT(std::fabs(e), 0.1);
}

TEST(SimWorldLidar, IntensityFollowsTheMaterial) {
  Scene scene;
  Box bright, dark;
  bright.pose = Pose::from_xyz_rpy({8, 3, 1}, 0, 0, 0);
  bright.half_extent = {0.5, 1, 1};
  bright.material = materials::kSignRed;
  dark.pose = Pose::from_xyz_rpy({8, -3, 1}, 0, 0, 0);
  dark.half_extent = {0.5, 1, 1};
  dark.material = materials::kBoardBlack;
  scene.boxes = {bright, dark};
  const BruteForceCaster caster(scene);
  const LidarRenderer renderer(vlp16());
  double bright_sum = 0, dark_sum = 0;
  int bright_n = 0, dark_n = 0;
  for (const WorldPoint& p : sweep(renderer, caster, standing(), 0)) {
    if (p.world.z < 0.15) continue;
    (p.world.y > 0 ? bright_sum : dark_sum) += p.sensor.intensity;
    ++(p.world.y > 0 ? bright_n : dark_n);
  }
  ASSERT_GT(bright_n, 50);
  ASSERT_GT(dark_n, 50);
  EXPECT_GT(bright_sum / bright_n, 10 * dark_sum / dark_n);
}

TEST(SimWorldLidar, DropoutsRemoveTheirShare) {
  const Scene scene;
  const GridCaster caster(scene);
  const auto all = sweep(LidarRenderer(vlp16(0.02, 0.0)), caster, standing(), 0).size();
  const auto kept = sweep(LidarRenderer(vlp16(0.02, 0.2)), caster, standing(), 0).size();
  EXPECT_NEAR(static_cast<double>(kept) / static_cast<double>(all), 0.8, 0.02);
}

double distance_to_box(const Box& box, Vec3 world) {
  const Pose inv = box.pose.inverse();
  const Vec3 q = inv.apply(world);
  const Vec3 h = box.half_extent;
  const Vec3 out{std::max(std::fabs(q.x) - h.x, 0.0), std::max(std::fabs(q.y) - h.y, 0.0),
                 std::max(std::fabs(q.z) - h.z, 0.0)};
  if (norm(out) > 0) return norm(out);
  return std::min({h.x - std::fabs(q.x), h.y - std::fabs(q.y), h.z - std::fabs(q.z)});
}

TEST(SimWorldLidar, DrivingPastABoxMovesItThroughTheCloudsAsThePoseSays) {
  Scene scene;
  Box box;
  box.pose = Pose::from_xyz_rpy({30, -5, 1}, 0, 0, 0.3);
  box.half_extent = {2, 1, 1};
  scene.boxes.push_back(box);
  const GridCaster caster(scene);
  const LidarRenderer renderer(vlp16(0.02));
  constexpr double kSpeed = 15.0;
  const PoseAtTime driving = [](std::int64_t t_ns) {
    return Pose::planar(kSpeed * static_cast<double>(t_ns) * 1e-9, 0, 0);
  };
  double previous_centroid = 0;
  for (int k = 0; k < 4; ++k) {
    const std::int64_t start = k * 500'000'000LL;
    double centroid = 0, worst = 0, worst_frozen = 0;
    int n = 0;
    for (const WorldPoint& p : sweep(renderer, caster, driving, start)) {
      if (p.world.z < 0.15) continue;
      // Every return lies on the box when placed with the pose at its own firing time...
      worst = std::max(worst, std::fabs(distance_to_box(box, p.world)));
      // ...and misses it with the pose of 50 ms later (the car is 0.75 m further on).
      const Pose late = driving(start + static_cast<std::int64_t>(p.t_s * 1e9) + 50'000'000) *
                        renderer.rig().vehicle_from_lidar;
      worst_frozen = std::max(
          worst_frozen,
          std::fabs(distance_to_box(box, late.apply({p.sensor.x, p.sensor.y, p.sensor.z}))));
      centroid += p.sensor.x;
      ++n;
    }
    ASSERT_GT(n, 50) << "sweep " << k;
    EXPECT_LT(worst, 0.1) << "sweep " << k;
    EXPECT_GT(worst_frozen, 0.5) << "sweep " << k;
    centroid /= n;
    // In the sensor's frame the box comes closer by what the car drove (7.5 m per 0.5 s),
    // within the shift of which faces are seen.
    if (k > 0) {
      EXPECT_NEAR(previous_centroid - centroid, 0.5 * kSpeed, 1.0) << "sweep " << k;
    }
    previous_centroid = centroid;
  }
}

TEST(SimWorldLidar, PacketsAreTheSameBytesForTheSameSeedAndDifferForAnother) {
  const Scene scene;
  const GridCaster caster(scene);
  std::array<std::uint8_t, lidar::kDataPacketBytes> a{}, b{}, c{};
  LidarRig rig = vlp16();
  LidarRenderer(rig).data_packet(123'456'789, caster, standing(), a);
  LidarRenderer(rig).data_packet(123'456'789, caster, standing(), b);
  rig.seed = 2;
  LidarRenderer(rig).data_packet(123'456'789, caster, standing(), c);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(SimWorldLidar, GridAndBruteForceCastersAgreeInTheTown) {
  World world(load_map(std::filesystem::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data/town.osm"));
  for (int i = 0; i < 30; ++i) world.park_car({20.0 + 6 * i, -5.5}, 0.0);
  world.add_actor(Actor::pedestrian("walker", {{60, -5}, {60, 5}}));
  Checkerboard board;
  board.pose = Pose::from_xyz_rpy({15, 5, 1}, -M_PI / 2, 0, -M_PI / 2);
  world.add_board(board);
  const Scene scene = world.scene(2.0);
  const BruteForceCaster brute(scene);
  const GridCaster grid(scene);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x(-220, 320), y(-160, 160), z(0.3, 3), angle(-M_PI, M_PI),
      pitch(-0.4, 0.2);
  int hits = 0, solids = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 o{x(rng), y(rng), z(rng)};
    const double a = angle(rng), e = pitch(rng);
    const Vec3 d{std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
    const auto h1 = brute.cast(o, d, 120), h2 = grid.cast(o, d, 120);
    ASSERT_EQ(h1.has_value(), h2.has_value()) << i;
    if (!h1) continue;
    ++hits;
    if (h1->normal.z < 0.99) ++solids;
    ASSERT_NEAR(h1->distance_m, h2->distance_m, 1e-9) << i;
    ASSERT_EQ(h1->material.reflectivity, h2->material.reflectivity) << i;
  }
  EXPECT_GT(hits, 10000);
  EXPECT_GT(solids, 100);
}

}  // namespace
}  // namespace zeus::sim_world
