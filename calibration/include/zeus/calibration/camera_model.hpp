// Camera intrinsics: pinhole with plumb_bob (k1 k2 p1 p2 k3) or rational (k1 k2 p1 p2 k3 k4 k5
// k6) distortion, or fisheye (equidistant, k1..k4), exactly as OpenCV defines them.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace zeus::calibration {

enum class DistortionModel { plumb_bob, rational_polynomial, equidistant };

// "plumb_bob", "rational_polynomial", "equidistant" (ROS names); "fisheye" and "radtan" are
// accepted on input. Throws InputError for anything else.
DistortionModel parse_distortion_model(const std::string& name);
const char* to_string(DistortionModel model);
std::size_t coefficient_count(DistortionModel model);

struct CameraModel {
  std::string name = "camera";
  int width = 0;
  int height = 0;
  DistortionModel model = DistortionModel::plumb_bob;
  double fx = 0, fy = 0, cx = 0, cy = 0, skew = 0;
  std::vector<double> distortion;  // coefficient_count(model) values

  cv::Matx33d camera_matrix() const { return {fx, skew, cx, 0, fy, cy, 0, 0, 1}; }
  // Throws InputError if sizes, focal lengths or the coefficient count are impossible.
  void validate(const std::string& source) const;
  // Pixel of a point in the camera frame (z forward); false if behind the camera.
  bool project(const Eigen::Vector3d& point, Eigen::Vector2d& pixel) const;
  // Normalised image coordinates (x/z, y/z) of distorted pixels.
  std::vector<cv::Point2d> undistort_normalised(const std::vector<cv::Point2d>& pixels) const;
};

// The projection, templated so Ceres can differentiate it. `d` holds the model's coefficients.
template <typename T>
bool project_point(DistortionModel model, const double* k, const double* d, const T* p, T* uv) {
  using std::atan;
  using std::sqrt;
  if (p[2] <= T(1e-9)) return false;
  const T x = p[0] / p[2];
  const T y = p[1] / p[2];
  T xd, yd;
  if (model == DistortionModel::equidistant) {
    const T r2 = x * x + y * y;
    if (r2 < T(1e-18)) {
      xd = x;
      yd = y;
    } else {
      const T r = sqrt(r2);
      const T theta = atan(r);
      const T t2 = theta * theta;
      const T theta_d =
          theta * (T(1) + t2 * (T(d[0]) + t2 * (T(d[1]) + t2 * (T(d[2]) + t2 * T(d[3])))));
      xd = x * theta_d / r;
      yd = y * theta_d / r;
    }
  } else {
    const T r2 = x * x + y * y;
    T radial = T(1) + r2 * (T(d[0]) + r2 * (T(d[1]) + r2 * T(d[4])));
    if (model == DistortionModel::rational_polynomial) {
      radial = radial / (T(1) + r2 * (T(d[5]) + r2 * (T(d[6]) + r2 * T(d[7]))));
    }
    xd = x * radial + T(2 * d[2]) * x * y + T(d[3]) * (r2 + T(2) * x * x);
    yd = y * radial + T(d[2]) * (r2 + T(2) * y * y) + T(2 * d[3]) * x * y;
  }
  // k = fx, fy, cx, cy, skew (skew in pixels, OpenCV's K(0,1)).
  uv[0] = T(k[0]) * xd + T(k[4]) * yd + T(k[2]);
  uv[1] = T(k[1]) * yd + T(k[3]);
  return true;
}

}  // namespace zeus::calibration
