// The grid clustering gives PCL's EuclideanClusterExtraction's clusters exactly: the same
// members, the same order, on the shapes a LIDAR scan gives and at the tolerance's edge.
#include "zeus/calibration/euclidean_clusters.hpp"

#include <gtest/gtest.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <cmath>
#include <limits>
#include <random>

namespace zc = zeus::calibration;

namespace {

std::vector<std::vector<int>> pcl_clusters(const std::vector<zc::ClusterPoint>& points,
                                           double tolerance, int min_points, int max_points) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
  cloud->is_dense = false;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(min_points);
  ec.setMaxClusterSize(max_points);
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  std::vector<pcl::PointIndices> found;
  ec.extract(found);
  std::vector<std::vector<int>> out;
  for (const auto& c : found) out.emplace_back(c.indices.begin(), c.indices.end());
  return out;
}

void expect_same(const std::vector<zc::ClusterPoint>& points, double tolerance, int min_points,
                 int max_points) {
  const auto ours = zc::euclidean_clusters(points, tolerance, min_points, max_points);
  const auto theirs = pcl_clusters(points, tolerance, min_points, max_points);
  ASSERT_EQ(ours.size(), theirs.size()) << "tolerance " << tolerance;
  for (std::size_t c = 0; c < ours.size(); ++c) EXPECT_EQ(ours[c], theirs[c]) << "cluster " << c;
}

// Scan-line-like points: rings of returns on a few surfaces at different ranges, in the
// (azimuth, elevation, scaled log range) space the board search clusters in.
std::vector<zc::ClusterPoint> scan(unsigned seed, int rings, double azimuth_step) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.004);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<zc::ClusterPoint> out;
  for (int ring = 0; ring < rings; ++ring) {
    for (double a = -1.2; a < 1.2; a += azimuth_step) {
      // Three objects in front of a wall, and gaps where nothing returns.
      double depth = 0.6 * std::log(8.0);
      if (std::abs(a - 0.3) < 0.2 && ring > 3) depth = 0.6 * std::log(3.0);
      if (std::abs(a + 0.5) < 0.1) depth = 0.6 * std::log(2.0 + 0.5 * a);
      if (std::abs(a - 0.8) < 0.05 && uni(rng) < 0.5) continue;
      out.push_back({static_cast<float>(a), static_cast<float>(-0.26 + 0.035 * ring),
                     static_cast<float>(depth + noise(rng))});
    }
  }
  return out;
}

}  // namespace

TEST(EuclideanClusters, MatchesPclOnScanLines) {
  for (unsigned seed = 1; seed <= 2; ++seed) {
    const auto points = scan(seed, 16, 0.0035);
    for (const double tolerance : {0.01, 0.0525, 0.2}) {
      expect_same(points, tolerance, 12, static_cast<int>(points.size()));
    }
  }
}

TEST(EuclideanClusters, MatchesPclOnRandomClumps) {
  std::mt19937 rng(3);
  std::normal_distribution<float> spread(0.0f, 0.05f);
  std::uniform_real_distribution<float> centre(-1.0f, 1.0f);
  std::vector<zc::ClusterPoint> points;
  for (int clump = 0; clump < 40; ++clump) {
    const zc::ClusterPoint c{centre(rng), centre(rng), centre(rng)};
    const int n = 1 + clump * 3;
    for (int i = 0; i < n; ++i) {
      points.push_back({c[0] + spread(rng), c[1] + spread(rng), c[2] + spread(rng)});
    }
  }
  std::shuffle(points.begin(), points.end(), rng);
  for (const double tolerance : {0.005, 0.03, 0.08, 0.5}) {
    expect_same(points, tolerance, 1, static_cast<int>(points.size()));
    expect_same(points, tolerance, 5, 60);
  }
}

// A lattice at exactly the tolerance is not joined (the test is strictly closer), one a
// little tighter is; duplicated points are handled as PCL handles them.
TEST(EuclideanClusters, MatchesPclAtTheToleranceAndOnOddPoints) {
  for (const float spacing : {0.1f, 0.0999999f, 0.1000001f}) {
    std::vector<zc::ClusterPoint> lattice;
    for (int i = 0; i < 10; ++i) {
      for (int j = 0; j < 10; ++j)
        lattice.push_back({spacing * static_cast<float>(i), spacing * static_cast<float>(j), 0.0f});
    }
    expect_same(lattice, 0.1, 1, 1000);
  }
  std::vector<zc::ClusterPoint> odd = {{0, 0, 0}, {0, 0, 0},     {5, 5, 5},
                                       {5, 5, 5}, {0.01f, 0, 0}, {9, 9, 9},
                                       {9, 9, 9}, {1e6f, 0, 0},  {-1e6f, 0, 3.0f}};
  expect_same(odd, 0.05, 1, 100);
  expect_same(odd, 0.05, 2, 100);
  // PCL asserts on a non-finite point; here such a point stays alone.
  odd.push_back({std::numeric_limits<float>::quiet_NaN(), 0, 0});
  odd.push_back({0, std::numeric_limits<float>::infinity(), 0});
  const auto with_bad = zc::euclidean_clusters(odd, 0.05, 1, 100);
  ASSERT_EQ(with_bad.size(), 7u);
  EXPECT_EQ(with_bad[0], (std::vector<int>{0, 1, 4}));
  EXPECT_EQ(with_bad.back(), (std::vector<int>{10}));
  EXPECT_EQ(zc::euclidean_clusters(odd, 0.05, 2, 100).size(), 3u);
  EXPECT_TRUE(zc::euclidean_clusters({}, 0.1, 1, 10).empty());
}
