// The RANSAC plane search gives exactly the inliers pcl::SACSegmentation gives (same model,
// same samples, same float distances) on scan-like clouds: a floor, walls, a tilted board and
// clutter, at several thresholds and iteration counts.
#include "zeus/calibration/plane_ransac.hpp"

#include <gtest/gtest.h>
#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <cmath>
#include <random>

namespace zc = zeus::calibration;

namespace {

std::vector<int> pcl_inliers(const std::vector<zc::ClusterPoint>& points, double threshold,
                             int iterations) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(threshold);
  seg.setMaxIterations(iterations);
  seg.setOptimizeCoefficients(false);
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  return {inliers.indices.begin(), inliers.indices.end()};
}

std::vector<zc::ClusterPoint> room(unsigned seed, std::size_t n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uni(-1.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  std::vector<zc::ClusterPoint> out;
  for (std::size_t i = 0; i < n; ++i) {
    const float u = 6.0f * uni(rng), v = 3.0f * uni(rng);
    switch (i % 5) {
      case 0:
      case 1:
        out.push_back({u, v, -1.6f + noise(rng)});
        break;  // floor
      case 2:
        out.push_back({8.0f + noise(rng), u, 0.8f * v});
        break;  // wall
      case 3:   // a board tilted about two axes, 3 m ahead
        out.push_back(
            {3.0f + 0.3f * u / 6 + 0.2f * v / 3 + noise(rng), 0.4f * u / 6, 0.3f * v / 3});
        break;
      default:
        out.push_back({4.0f * uni(rng), 4.0f * uni(rng), 2.0f * uni(rng)});  // clutter
    }
  }
  return out;
}

}  // namespace

TEST(PlaneRansac, SameInliersAsPclSegmentation) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const auto points = room(seed, 6000 + 1001 * seed);
    for (const double threshold : {0.01, 0.03, 0.1}) {
      for (const int iterations : {5, 100, 200}) {
        const auto ours = zc::ransac_plane(points, threshold, iterations);
        EXPECT_GT(ours.size(), 100u);
        EXPECT_EQ(ours, pcl_inliers(points, threshold, iterations))
            << "seed " << seed << ", threshold " << threshold << ", " << iterations
            << " iterations";
      }
    }
  }
}

// The board alone after the floor and the wall have been taken away; too few points for a
// plane; and returns exactly at the threshold (the inlier test is strict).
TEST(PlaneRansac, SameAsPclOnSmallAndEdgeCases) {
  auto points = room(9, 3000);
  std::vector<zc::ClusterPoint> board;
  for (std::size_t i = 3; i < points.size(); i += 5) board.push_back(points[i]);
  EXPECT_EQ(zc::ransac_plane(board, 0.03, 100), pcl_inliers(board, 0.03, 100));
  EXPECT_TRUE(zc::ransac_plane({}, 0.03, 100).empty());
  const std::vector<zc::ClusterPoint> two = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_EQ(zc::ransac_plane(two, 0.03, 100), pcl_inliers(two, 0.03, 100));
  std::vector<zc::ClusterPoint> layers;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) {
      const auto u = static_cast<float>(i), v = static_cast<float>(j);
      layers.push_back({u, v, 0.0f});
      layers.push_back({u, v, 0.25f});
      layers.push_back({u, v, -0.5f});
    }
  }
  for (const double threshold : {0.25, 0.2500001, 0.5}) {
    EXPECT_EQ(zc::ransac_plane(layers, threshold, 50), pcl_inliers(layers, threshold, 50))
        << threshold;
  }
}
