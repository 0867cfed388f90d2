// Euclidean clustering on a uniform grid: the connected components of "closer than the
// tolerance", exactly as PCL's EuclideanClusterExtraction defines and orders them (the same
// float distances, each cluster's indices ascending, clusters largest first with PCL's sort),
// at a fraction of the cost of its kd-tree radius searches on the dense, evenly spread points
// of a LIDAR scan.
#pragma once

#include <array>
#include <vector>

namespace zeus::calibration {

using ClusterPoint = std::array<float, 3>;

// Clusters of at least `min_points` and at most `max_points` points; indices into `points`.
// Points with a non-finite coordinate join no other point.
std::vector<std::vector<int>> euclidean_clusters(const std::vector<ClusterPoint>& points,
                                                 double tolerance, int min_points, int max_points);

}  // namespace zeus::calibration
