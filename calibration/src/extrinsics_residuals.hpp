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

struct PointOnPlane {
  Eigen::Vector3d point;
  double inv_sigma;
  template <typename T>
  bool operator()(const T* q, const T* t, const T* rvec, const T* tvec, T* residual) const {
    T b[3];
    lidar_to_board(q, t, rvec, tvec, point, b);
    residual[0] = b[2] * T(inv_sigma);
    return true;
  }
};

// Distance of an edge return to the board's outline, in the board plane.
struct PointOnEdge {
  Eigen::Vector3d point;
  double cx, cy, hx, hy;  // outline centre and half sizes, board frame
  double inv_sigma;
  template <typename T>
  bool operator()(const T* q, const T* t, const T* rvec, const T* tvec, T* residual) const {
    T b[3];
    lidar_to_board(q, t, rvec, tvec, point, b);
    using std::abs;
    using std::sqrt;
    const T dx = abs(b[0] - T(cx)) - T(hx);
    const T dy = abs(b[1] - T(cy)) - T(hy);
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
