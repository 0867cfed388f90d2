// LIDAR perception on rendered revolutions: the ground plane, one cluster per object, and the
// voxel-grid clustering giving exactly the clusters PCL's EuclideanClusterExtraction gives.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "rendered_cloud.hpp"
#include "zeus/reference/perception/lidar_perception.hpp"
#include "zeus/reference/perception/pcl_pipeline.hpp"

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

}  // namespace
}  // namespace zeus::reference::testing
