// LIDAR perception on rendered revolutions: the ground plane, one cluster per object, and the
// voxel-grid clustering giving exactly the clusters PCL's EuclideanClusterExtraction gives.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "rendered_cloud.hpp"
#include "zeus/reference/perception/lidar_perception.hpp"
#include "zeus/reference/perception/pcl_pipeline.hpp"
#include "zeus/sim_world/rig.hpp"
#include "zeus/sim_world/scenario.hpp"

namespace zeus::reference::testing {
namespace {

constexpr double kHeight = 1.9;

sim_world::LidarRig hdl32() {
  sim_world::LidarRig rig;
  rig.model = lidar::Model::kHdl32e;
  rig.calibration = lidar::builtin_calibration(rig.model);
  return rig;
}

struct Object {
  Eigen::Vector2d centre;
  double radius;  // a visible side's centroid lies within this of the centre (the car: its rear)
};
const std::vector<Object> kObjects{{{12, 4}, 2.5}, {{8, -2}, 0.5}, {{15, -7}, 0.5}, {{16, 7}, 0.5}};

// Exactly one cluster near each object, and no other clusters.
void expect_one_cluster_per_object(const PerceptionResult& r, const char* who) {
  EXPECT_EQ(r.clusters.size(), kObjects.size()) << who;
  for (const Cluster& c : r.clusters)
    std::printf("%s: cluster of %zu at %.2f %.2f %.2f\n", who, c.indices.size(), c.centroid.x(),
                c.centroid.y(), c.centroid.z());
  for (const Object& o : kObjects) {
    int near = 0;
    for (const Cluster& c : r.clusters)
      if ((c.centroid.head<2>().cast<double>() - o.centre).norm() < o.radius) ++near;
    EXPECT_EQ(near, 1) << who << ": object at " << o.centre.transpose();
  }
}

TEST(LidarPerception, FindsTheGroundAndOneClusterPerObject) {
  const auto cloud = render_revolution(street_scene(), hdl32(), kHeight);
  ASSERT_GT(cloud.size(), 30000u);
  LidarPerception perception({});
  const PerceptionResult r = perception.process(cloud, 0);
  EXPECT_NEAR(r.ground.c, -kHeight, 0.03);
  EXPECT_NEAR(r.ground.a, 0, 0.005);
  EXPECT_NEAR(r.ground.b, 0, 0.005);
  expect_one_cluster_per_object(r, "fast");
}

TEST(LidarPerception, PclBaselineFindsTheSameObjects) {
  const auto cloud = render_revolution(street_scene(), hdl32(), kHeight);
  const PerceptionResult r = pcl_perception({}, cloud);
  EXPECT_NEAR(r.ground.c, -kHeight, 0.05);
  expect_one_cluster_per_object(r, "pcl");
}

TEST(LidarPerception, ClusteringIsExactlyPclsOnTheSamePoints) {
  const auto cloud = render_revolution(street_scene(), hdl32(), kHeight);
  const PerceptionConfig config;
  const PerceptionResult pcl = pcl_perception(config, cloud);
  const std::vector<Cluster> ours =
      euclidean_clusters(cloud, pcl.obstacle_indices, config.cluster_tolerance,
                         config.min_cluster_points, config.max_cluster_points);
  ASSERT_EQ(ours.size(), pcl.clusters.size());
  for (std::size_t i = 0; i < ours.size(); ++i) EXPECT_EQ(ours[i].indices, pcl.clusters[i].indices);
}

TEST(LidarPerception, ClusteringIsExactlyPclsOnRandomPoints) {
  // Random blobs, some touching: chains of points decide what joins.
  std::mt19937 rng(3);
  std::normal_distribution<float> spread(0, 0.4f);
  std::uniform_real_distribution<float> where(-15, 15);
  std::vector<Eigen::Vector3f> cloud;
  for (int blob = 0; blob < 40; ++blob) {
    const Eigen::Vector3f c(where(rng), where(rng), 0);
    for (int i = 0; i < 60; ++i)
      cloud.emplace_back(c + Eigen::Vector3f(spread(rng), spread(rng), spread(rng)));
  }
  PerceptionConfig config;
  config.ground_threshold = -100;  // nothing is ground: compare the clustering alone
  config.crop = {-30, 30, -30, 30, -30, 30};
  const PerceptionResult pcl = pcl_perception(config, cloud);
  std::vector<std::uint32_t> all(cloud.size());
  for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  const std::vector<Cluster> ours = euclidean_clusters(
      cloud, all, config.cluster_tolerance, config.min_cluster_points, config.max_cluster_points);
  ASSERT_EQ(ours.size(), pcl.clusters.size());
  for (std::size_t i = 0; i < ours.size(); ++i) EXPECT_EQ(ours[i].indices, pcl.clusters[i].indices);
}

TEST(LidarPerception, PedestrianDetectionEstimatesTheCentreNotTheFront) {
  const auto cloud = render_revolution(street_scene(), hdl32(), kHeight);
  LidarPerception perception({});
  const PerceptionResult r = perception.process(cloud, 0);
  for (const Cluster& c : r.clusters) {
    if ((c.centroid.head<2>().cast<double>() - Eigen::Vector2d(8, -2)).norm() > 1.0) continue;
    const Detection d = cluster_detection(c, ObjectClass::kPedestrian);
    const double front = (c.centroid.head<2>().cast<double>() - Eigen::Vector2d(8, -2)).norm();
    const double centre = (d.position.head<2>() - Eigen::Vector2d(8, -2)).norm();
    EXPECT_LT(centre, front);
    EXPECT_LT(centre, 0.08);
  }
}

// The challenge scenarios' people and deer through the default rig's VLP-16 (2 degrees between
// beams: 1 m apart at 30 m), from the car in its lane at the scenario's start heading, as
// zeus-autonomy configures perception: each is one cluster of its class from 30 m on, early
// enough to slow down for it. With plain Euclidean clusters a person there is two one-row
// clusters with no height at all.
void expect_seen_from_afar(const char* scenario_name, double z_scale, int* misses) {
  const auto file = std::filesystem::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data/scenarios" /
                    (std::string(scenario_name) + ".yaml");
  const sim_world::Scenario scenario = sim_world::load_scenario(file);
  const sim_world::World world =
      sim_world::build_world(scenario, sim_world::scenario_map(scenario));
  const sim_world::SensorRig rig = sim_world::load_rig(*scenario.rig_path);
  const sim_world::Scene scene = world.scene(0);
  PerceptionConfig config;
  config.crop = {.x_min = -10, .x_max = 40, .y_min = -15, .y_max = 15, .z_min = -1, .z_max = 2.5};
  config.cluster_z_scale = z_scale;
  ClassifierConfig classes;
  const auto mount = rig.lidar.vehicle_from_lidar.t;
  classes.sensor = Eigen::Vector3d(mount.x, mount.y, mount.z);
  const double yaw = scenario.start.yaw_rad;
  const Eigen::Vector2d heading(std::cos(yaw), std::sin(yaw)), left(-heading.y(), heading.x());
  const Eigen::Vector2d start(scenario.start.x, scenario.start.y);
  for (std::size_t i = 0; i < world.actors().size(); ++i) {
    const auto at = world.actor_state(i, 0).position;
    const Eigen::Vector2d actor(at.x, at.y);
    const bool deer = world.actors()[i].shape == sim_world::ActorShape::kBox;
    for (double range = 30; range >= 8; range -= 2) {
      // The car where its LIDAR is `range` ahead of the actor (along the lane).
      const double ahead = (actor - start).dot(heading) - mount.x - range;
      const Eigen::Vector2d car = start + heading * ahead;
      LidarPerception perception(config);
      const PerceptionResult r = perception.process(
          render_from_car(scene, rig.lidar, sim_world::Pose::planar(car.x(), car.y(), yaw)), 0);
      const Eigen::Vector2d in_car((actor - car).dot(heading), (actor - car).dot(left));
      int near = 0;
      ObjectClass seen_as = ObjectClass::kUnknown;
      for (const Cluster& c : r.clusters)
        if ((c.centroid.head<2>().cast<double>() - in_car).norm() < 1.2)
          ++near, seen_as = classify_cluster(c, r.ground, classes);
      const ObjectClass expected = deer ? ObjectClass::kAnimal : ObjectClass::kPedestrian;
      if (near != 1 || seen_as != expected) ++*misses;
      if (z_scale < 1) {
        EXPECT_EQ(near, 1) << scenario_name << ": " << world.actors()[i].name << " at " << range
                           << " m";
        EXPECT_EQ(seen_as, expected)
            << scenario_name << ": " << world.actors()[i].name << " at " << range << " m";
      }
    }
  }
}

TEST(LidarPerception, AVlp16SeesThePeopleAndTheDeerBesideTheLaneFrom30m) {
  int misses = 0;
  expect_seen_from_afar("pedestrian_crosswalk", 0.25, &misses);
  expect_seen_from_afar("deer", 0.25, &misses);
  EXPECT_EQ(misses, 0);
  // Plain Euclidean clusters split them into rows beyond about 14 m.
  int euclidean_misses = 0;
  expect_seen_from_afar("pedestrian_crosswalk", 1.0, &euclidean_misses);
  EXPECT_GT(euclidean_misses, 10);
}

}  // namespace
}  // namespace zeus::reference::testing
