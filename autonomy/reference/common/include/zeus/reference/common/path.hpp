// A planar path in the map frame (x east, y north, metres): a polyline with its arc length,
// heading and curvature at each vertex, sampled anywhere by arc length. The path the planner
// smooths, the velocity planner measures along and the controller tracks.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace zeus::reference {

struct PathPoint {
  double s = 0;  // arc length from the path's start
  double x = 0, y = 0;
  double heading = 0;    // radians, counter-clockwise from +x, continuous (no wrap) along s
  double curvature = 0;  // 1/m, positive turning left
};

struct PathProjection {
  double s = 0;        // arc length of the nearest point
  double lateral = 0;  // signed distance, positive left of the path
};

class Path {
 public:
  Path() = default;
  // Throws std::invalid_argument for fewer than two points or two equal consecutive points.
  explicit Path(const std::vector<Eigen::Vector2d>& points);

  double length() const { return points_.empty() ? 0 : points_.back().s; }
  const std::vector<PathPoint>& points() const { return points_; }
  bool empty() const { return points_.empty(); }
  // Linear interpolation between vertices; s is clamped to [0, length()].
  PathPoint at(double s) const;
  // The nearest point of the polyline to p.
  PathProjection project(const Eigen::Vector2d& p) const;

 private:
  std::vector<PathPoint> points_;
};

// Wraps an angle into (-pi, pi].
double wrap_angle(double a);

}  // namespace zeus::reference
