// One board corner's reprojection residual through the camera model, for Ceres.
#pragma once

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "zeus/calibration/camera_model.hpp"

namespace zeus::calibration {

struct CornerResidual {
  DistortionModel model;
  std::array<double, 5> k;
  std::vector<double> d;
  cv::Point3d corner;
  cv::Point2d observed;
  double inv_sigma;

  template <typename T>
  bool operator()(const T* rvec, const T* tvec, T* residual) const {
    const T board[3] = {T(corner.x), T(corner.y), T(corner.z)};
    T cam[3];
    ceres::AngleAxisRotatePoint(rvec, board, cam);
    for (int i = 0; i < 3; ++i) cam[i] += tvec[i];
    T uv[2];
    if (!project_point(model, k.data(), d.data(), cam, uv)) return false;
    residual[0] = (uv[0] - T(observed.x)) * T(inv_sigma);
    residual[1] = (uv[1] - T(observed.y)) * T(inv_sigma);
    return true;
  }

  static ceres::CostFunction* create(const CameraModel& c, const cv::Point3d& corner,
                                     const cv::Point2d& observed, double sigma_px) {
    return new ceres::AutoDiffCostFunction<CornerResidual, 2, 3, 3>(new CornerResidual{
        c.model, {c.fx, c.fy, c.cx, c.cy, c.skew}, c.distortion, corner, observed, 1.0 / sigma_px});
  }
};

}  // namespace zeus::calibration
