// The local path from the route's polyline: resampled every `spacing_m` and smoothed by
// minimising the paper's energy
//   E = w_curvature sum |p[i-1] - 2 p[i] + p[i+1]|^2      (curvature)
//     + w_curvature_rate sum |third difference|^2          (its change: curvature-continuous)
//     + w_deviation sum |p[i] - q[i]|^2                    (staying on the lane centre q)
//     + w_obstacle sum over obstacles of (clearance - d)^2 while d < clearance (pushed away)
// with both ends held. Without obstacles E is quadratic and solved exactly (sparse Cholesky,
// x and y apart); obstacle terms are linearised about the previous solution for a few rounds.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "zeus/reference/common/path.hpp"

namespace zeus::reference {

struct PathSmootherConfig {
  double spacing_m = 1.0;
  double w_curvature = 2.0;
  double w_curvature_rate = 40.0;
  double w_deviation = 1.0;
  double w_obstacle = 50.0;
  double obstacle_clearance_m = 2.0;
  int obstacle_rounds = 3;
};

struct PathObstacle {
  Eigen::Vector2d centre;
  double radius_m = 0.5;
};

// Throws std::invalid_argument for fewer than two distinct points.
std::vector<Eigen::Vector2d> smooth_polyline(const std::vector<Eigen::Vector2d>& polyline,
                                             const PathSmootherConfig& config = {},
                                             const std::vector<PathObstacle>& obstacles = {});
Path smooth_path(const std::vector<Eigen::Vector2d>& polyline,
                 const PathSmootherConfig& config = {},
                 const std::vector<PathObstacle>& obstacles = {});

// The polyline at equal arc-length steps (its corners cut by at most the step).
std::vector<Eigen::Vector2d> resample_polyline(const std::vector<Eigen::Vector2d>& polyline,
                                               double spacing_m);

}  // namespace zeus::reference
