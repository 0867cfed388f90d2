#include "zeus/calibration/plane_ransac.hpp"

#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include <cmath>
#include <numeric>

namespace zeus::calibration {
namespace {

// PCL's plane model with its inlier count over columns of x, y and z. PCL's own count takes
// |(a, b, c, d) . (x, y, z, 1)| as Eigen's SSE dot product sums it, (a x + c z) + (b y + d),
// and compares that float with the double threshold; here each lane does the same.
class ColumnPlaneModel : public pcl::SampleConsensusModelPlane<pcl::PointXYZ> {
 public:
  ColumnPlaneModel(const PointCloudConstPtr& cloud, const pcl::Indices& indices)
      : pcl::SampleConsensusModelPlane<pcl::PointXYZ>(cloud, indices, false) {
    x_.reserve(indices.size());
    y_.reserve(indices.size());
    z_.reserve(indices.size());
    for (const int i : indices) {
      const auto& p = (*cloud)[static_cast<std::size_t>(i)];
      x_.push_back(p.x);
      y_.push_back(p.y);
      z_.push_back(p.z);
    }
  }

  // PCL's own test of a sample, without the message it prints at error level for every
  // degenerate draw: those are expected in sparse clusters, and the board search reports its
  // own reasons, so the messages only buried zeus-calib's output.
  bool isSampleGood(const pcl::Indices& samples) const override {
    if (samples.size() != sample_size_) return false;
    const auto p0 = (*input_)[static_cast<std::size_t>(samples[0])].getVector3fMap();
    const auto p1 = (*input_)[static_cast<std::size_t>(samples[1])].getVector3fMap();
    const auto p2 = (*input_)[static_cast<std::size_t>(samples[2])].getVector3fMap();
    return (p1 - p0).cross(p2 - p0).stableNorm() >= Eigen::NumTraits<float>::dummy_precision();
  }

  std::size_t countWithinDistance(const Eigen::VectorXf& model,
                                  const double threshold) const override {
    if (!isModelValid(model)) return 0;
    const float a = model[0], b = model[1], c = model[2], d = model[3];
    // float < double threshold is float <= the largest float below the threshold.
    float below = static_cast<float>(threshold);
    if (static_cast<double>(below) >= threshold) below = std::nextafter(below, -INFINITY);
    const std::size_t n = x_.size();
    const float* x = x_.data();
    const float* y = y_.data();
    const float* z = z_.data();
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const float distance = (a * x[i] + c * z[i]) + (b * y[i] + d);
      count += std::abs(distance) <= below ? 1u : 0u;
    }
    return count;
  }

 private:
  std::vector<float> x_, y_, z_;
};

}  // namespace

std::vector<int> ransac_plane(const std::vector<ClusterPoint>& points, double threshold,
                              int max_iterations) {
  if (points.empty()) return {};
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(points.size());
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
  pcl::Indices all(points.size());
  std::iota(all.begin(), all.end(), 0);
  // As pcl::SACSegmentation sets it up for SACMODEL_PLANE and SAC_RANSAC.
  const auto model = std::make_shared<ColumnPlaneModel>(cloud, all);
  pcl::RandomSampleConsensus<pcl::PointXYZ> sac(model, threshold);
  sac.setMaxIterations(max_iterations);
  if (!sac.computeModel(0)) return {};
  pcl::Indices inliers;
  sac.getInliers(inliers);
  return {inliers.begin(), inliers.end()};
}

}  // namespace zeus::calibration
