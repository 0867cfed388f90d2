#include "zeus/reference/planning/path_smoother.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <stdexcept>

namespace zeus::reference {

std::vector<Eigen::Vector2d> resample_polyline(const std::vector<Eigen::Vector2d>& polyline,
                                               double spacing_m) {
  std::vector<double> s{0};
  for (std::size_t i = 1; i < polyline.size(); ++i)
    s.push_back(s.back() + (polyline[i] - polyline[i - 1]).norm());
  if (polyline.size() < 2 || s.back() < 1e-6)
    throw std::invalid_argument("resample_polyline: fewer than two distinct points");
  const int n = std::max(1, static_cast<int>(std::round(s.back() / spacing_m)));
  std::vector<Eigen::Vector2d> out;
  out.reserve(n + 1);
  std::size_t seg = 1;
  for (int k = 0; k <= n; ++k) {
    const double at = s.back() * k / n;
    while (seg + 1 < s.size() && s[seg] < at) ++seg;
    const double length = s[seg] - s[seg - 1];
    const double f = length > 1e-12 ? std::clamp((at - s[seg - 1]) / length, 0.0, 1.0) : 0.0;
    out.push_back(polyline[seg - 1] + f * (polyline[seg] - polyline[seg - 1]));
  }
  return out;
}

namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

// Adds w * (sum_k c_k x[i + k])^2 to the quadratic form, for every i where it fits.
void add_difference(Triplets& t, int n, const std::vector<double>& c, double w) {
  const int m = static_cast<int>(c.size());
  for (int i = 0; i + m <= n; ++i)
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) t.emplace_back(i + a, i + b, w * c[a] * c[b]);
}

}  // namespace

std::vector<Eigen::Vector2d> smooth_polyline(const std::vector<Eigen::Vector2d>& polyline,
                                             const PathSmootherConfig& config,
                                             const std::vector<PathObstacle>& obstacles) {
  const auto q = resample_polyline(polyline, config.spacing_m);
  const int n = static_cast<int>(q.size());
  if (n < 4) return q;
  const double h = (q[1] - q[0]).norm();
  // Differences scaled by the step so the weights mean the same at any spacing.
  const double wc = config.w_curvature / std::pow(h, 4) * h;
  const double wr = config.w_curvature_rate / std::pow(h, 6) * h;
  Triplets base;
  add_difference(base, n, {1, -2, 1}, wc);
  add_difference(base, n, {-1, 3, -3, 1}, wr);
  for (int i = 0; i < n; ++i) base.emplace_back(i, i, config.w_deviation * h);
  constexpr double kHold = 1e9;  // the ends stay where the route starts and ends
  base.emplace_back(0, 0, kHold);
  base.emplace_back(n - 1, n - 1, kHold);

  std::vector<Eigen::Vector2d> p = q;
  const int rounds = obstacles.empty() ? 1 : 1 + config.obstacle_rounds;
  for (int round = 0; round < rounds; ++round) {
    Triplets t = base;
    Eigen::VectorXd bx(n), by(n);
    for (int i = 0; i < n; ++i) {
      bx[i] = config.w_deviation * h * q[i].x();
      by[i] = config.w_deviation * h * q[i].y();
    }
    bx[0] += kHold * q[0].x(), by[0] += kHold * q[0].y();
    bx[n - 1] += kHold * q[n - 1].x(), by[n - 1] += kHold * q[n - 1].y();
    if (round > 0) {
      // (clearance - |p - c|)^2 linearised along the direction away from the obstacle: a
      // spring pulling p to the point `clearance` from its centre.
      for (int i = 1; i + 1 < n; ++i) {
        for (const PathObstacle& o : obstacles) {
          const Eigen::Vector2d d = p[i] - o.centre;
          const double want = o.radius_m + config.obstacle_clearance_m;
          if (d.norm() >= want || d.norm() < 1e-9) continue;
          const Eigen::Vector2d target = o.centre + d.normalized() * want;
          t.emplace_back(i, i, config.w_obstacle * h);
          bx[i] += config.w_obstacle * h * target.x();
          by[i] += config.w_obstacle * h * target.y();
        }
      }
    }
    Eigen::SparseMatrix<double> a(n, n);
    a.setFromTriplets(t.begin(), t.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(a);
    if (solver.info() != Eigen::Success) throw std::invalid_argument("smooth_polyline: singular");
    const Eigen::VectorXd x = solver.solve(bx), y = solver.solve(by);
    for (int i = 0; i < n; ++i) p[i] = {x[i], y[i]};
  }
  return p;
}

Path smooth_path(const std::vector<Eigen::Vector2d>& polyline, const PathSmootherConfig& config,
                 const std::vector<PathObstacle>& obstacles) {
  return Path(resample_polyline(smooth_polyline(polyline, config, obstacles), config.spacing_m));
}

}  // namespace zeus::reference
