// The same steps with PCL's stock components and defaults: CropBox, SACSegmentation (RANSAC
// plane), the inliers removed, EuclideanClusterExtraction on a k-d tree. The baseline the fast
// pipeline is benchmarked and compared against; stateless (no plane smoothing).
#pragma once

#include <vector>

#include "zeus/reference/perception/lidar_perception.hpp"

namespace zeus::reference {

PerceptionResult pcl_perception(const PerceptionConfig& config,
                                const std::vector<Eigen::Vector3f>& cloud);

}  // namespace zeus::reference
