// Ceres residuals of the joint refinement: LIDAR board points against the board plane, LIDAR
// edge points against the board outline, the extrinsic's rotation on a manifold.
#pragma once

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Core>

namespace zeus::calibration {

// Unit quaternion (w, x, y, z); the tangent is a rotation vector in radians applied on the
// left, so the tangent-space covariance is directly small rotations about the camera's axes.
struct LeftRotationVector {
  template <typename T>
  bool Plus(const T* x, const T* delta, T* x_plus_delta) const {
    T q_delta[4];
    ceres::AngleAxisToQuaternion(delta, q_delta);
    ceres::QuaternionProduct(q_delta, x, x_plus_delta);
    return true;
  }
  template <typename T>
  bool Minus(const T* y, const T* x, T* y_minus_x) const {
    const T x_inverse[4] = {x[0], -x[1], -x[2], -x[3]};
    T d[4];
    ceres::QuaternionProduct(y, x_inverse, d);
    ceres::QuaternionToAngleAxis(d, y_minus_x);
    return true;
  }
};

// A LIDAR point in the board frame, through the extrinsic and the board pose.
template <typename T>
void lidar_to_board(const T* q, const T* t, const T* rvec, const T* tvec, const Eigen::Vector3d& p,
                    T* out) {
  const T pl[3] = {T(p.x()), T(p.y()), T(p.z())};
  T pc[3];
  ceres::UnitQuaternionRotatePoint(q, pl, pc);
  for (int i = 0; i < 3; ++i) pc[i] += t[i] - tvec[i];
  const T inverse[3] = {-rvec[0], -rvec[1], -rvec[2]};
  ceres::AngleAxisRotatePoint(inverse, pc, out);
}

// A LIDAR return against the board plane, measured along its beam. Range noise lies along the
// beam, not along the plane's normal: the distance along the beam is the range error itself,
// while the perpendicular distance mixes in the beam's slant and tilts a fitted plane towards
// the beams (by a tenth of a degree with 2 cm noise at 30 deg incidence). The beam runs from
// the LIDAR's origin through the return.
struct PointOnPlane {
  Eigen::Vector3d point;
  double inv_sigma;  // 1 / range noise (m)
  template <typename T>
  bool operator()(const T* q, const T* t, const T* rvec, const T* tvec, T* residual) const {
    T b[3], o[3];
    lidar_to_board(q, t, rvec, tvec, point, b);
    lidar_to_board(q, t, rvec, tvec, Eigen::Vector3d::Zero().eval(), o);
    // From the return back along the beam to the plane z = 0: b.z / (b.z - o.z) of the range.
    residual[0] = b[2] / (b[2] - o[2]) * T(point.norm() * inv_sigma);
    return true;
  }
};

// Where a LIDAR beam from the origin through `point` crosses the board plane z = 0, in the
// board frame (x, y).
template <typename T>
void beam_on_board(const T* q, const T* t, const T* rvec, const T* tvec,
                   const Eigen::Vector3d& point, T* xy) {
  T b[3], o[3];
  lidar_to_board(q, t, rvec, tvec, point, b);
  lidar_to_board(q, t, rvec, tvec, Eigen::Vector3d::Zero().eval(), o);
  const T s = -o[2] / (b[2] - o[2]);
  xy[0] = o[0] + s * (b[0] - o[0]);
  xy[1] = o[1] + s * (b[1] - o[1]);
}

// The board's outline against a scan line's end. The outermost return only says that the edge
// lies between its beam and the next one, which missed: the outermost return itself is inside
// the edge by half a beam step on average, so both beams are carried onto the board plane (which
// also removes the range noise) and the edge is expected at their midpoint, with the variance of
// a uniform position over the interval (length^2 / 12) plus `extra_sigma` for what else blurs
// an edge (beam width, mixed returns). Without the next beam (hull vertices, in clouds without
// scan lines) the return's own beam, carried onto the board plane, is the edge estimate.
struct PointOnEdge {
  Eigen::Vector3d point;
  Eigen::Vector3d beyond;  // the next beam's direction; zero when unknown
  double cx, cy, hx, hy;   // outline centre and half sizes, board frame
  double inv_sigma;
  template <typename T>
  bool operator()(const T* q, const T* t, const T* rvec, const T* tvec, T* residual) const {
    T e[2];
    if (beyond.squaredNorm() > 0) {
      T a[2], c[2];
      beam_on_board(q, t, rvec, tvec, point, a);
      beam_on_board(q, t, rvec, tvec, beyond, c);
      e[0] = (a[0] + c[0]) / T(2);
      e[1] = (a[1] + c[1]) / T(2);
    } else {
      beam_on_board(q, t, rvec, tvec, point, e);
    }
    using std::abs;
    using std::sqrt;
    const T dx = abs(e[0] - T(cx)) - T(hx);
    const T dy = abs(e[1] - T(cy)) - T(hy);
    T d;
    if (dx <= T(0) && dy <= T(0)) {
      d = dx > dy ? dx : dy;  // inside: to the nearest side (negative)
    } else if (dx > T(0) && dy > T(0)) {
      d = sqrt(dx * dx + dy * dy);  // beyond a corner
    } else {
      d = dx > dy ? dx : dy;
    }
    residual[0] = d * T(inv_sigma);
    return true;
  }
};

}  // namespace zeus::calibration
