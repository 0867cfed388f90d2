// RANSAC plane detection: PCL's RandomSampleConsensus with its plane model (the same samples,
// the same seed, the same inliers as pcl::SACSegmentation gives), with the inlier count, the
// step every iteration repeats over the whole cloud, done on columns of coordinates that the
// compiler vectorises, giving the very float distances PCL's own count computes.
#pragma once

#include <vector>

#include "zeus/calibration/euclidean_clusters.hpp"

namespace zeus::calibration {

// Indices into `points` of the best plane's inliers (closer than `threshold`); empty when no
// plane was found.
std::vector<int> ransac_plane(const std::vector<ClusterPoint>& points, double threshold,
                              int max_iterations);

}  // namespace zeus::calibration
