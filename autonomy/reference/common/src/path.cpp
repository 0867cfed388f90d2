#include "zeus/reference/common/path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace zeus::reference {

double wrap_angle(double a) {
  a = std::remainder(a, 2 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2 * std::numbers::pi : a;
}

Path::Path(const std::vector<Eigen::Vector2d>& points) {
  if (points.size() < 2)
    throw std::invalid_argument("path: needs at least two points, got " +
                                std::to_string(points.size()));
  points_.resize(points.size());
  double s = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i > 0) {
      const double step = (points[i] - points[i - 1]).norm();
      if (step <= 1e-9)
        throw std::invalid_argument("path: points " + std::to_string(i - 1) + " and " +
                                    std::to_string(i) + " coincide");
      s += step;
    }
    points_[i].s = s;
    points_[i].x = points[i].x();
    points_[i].y = points[i].y();
  }
  // Heading of each segment, unwrapped; a vertex takes the mean of its neighbouring segments.
  std::vector<double> segment(points.size() - 1);
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Eigen::Vector2d d = points[i + 1] - points[i];
    segment[i] = std::atan2(d.y(), d.x());
    if (i > 0) segment[i] = segment[i - 1] + wrap_angle(segment[i] - segment[i - 1]);
  }
  points_.front().heading = segment.front();
  points_.back().heading = segment.back();
  for (std::size_t i = 1; i + 1 < points.size(); ++i) {
    points_[i].heading = 0.5 * (segment[i - 1] + segment[i]);
    // Turning angle over the mean of the two segment lengths.
    const double ds = 0.5 * (points_[i + 1].s - points_[i - 1].s);
    points_[i].curvature = (segment[i] - segment[i - 1]) / ds;
  }
  if (points.size() > 2) {
    points_.front().curvature = points_[1].curvature;
    points_.back().curvature = points_[points.size() - 2].curvature;
  }
}

PathPoint Path::at(double s) const {
  if (points_.empty()) return {};
  s = std::clamp(s, 0.0, length());
  const auto it = std::upper_bound(points_.begin(), points_.end(), s,
                                   [](double v, const PathPoint& p) { return v < p.s; });
  if (it == points_.end()) return points_.back();
  const PathPoint& b = *it;
  const PathPoint& a = *(it - 1);
  const double f = (s - a.s) / (b.s - a.s);
  PathPoint p;
  p.s = s;
  p.x = a.x + f * (b.x - a.x);
  p.y = a.y + f * (b.y - a.y);
  p.heading = a.heading + f * (b.heading - a.heading);
  p.curvature = a.curvature + f * (b.curvature - a.curvature);
  return p;
}

PathProjection Path::project(const Eigen::Vector2d& p) const {
  PathProjection best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
    const Eigen::Vector2d a(points_[i].x, points_[i].y);
    const Eigen::Vector2d b(points_[i + 1].x, points_[i + 1].y);
    const Eigen::Vector2d ab = b - a;
    const double f = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector2d q = a + f * ab;
    const double d2 = (p - q).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best.s = points_[i].s + f * (points_[i + 1].s - points_[i].s);
      const double cross = ab.x() * (p - a).y() - ab.y() * (p - a).x();
      best.lateral = std::copysign(std::sqrt(d2), cross);
    }
  }
  return best;
}

}  // namespace zeus::reference
