// Board pose from corner observations by nonlinear least squares (Ceres), using OpenCV's
// pinhole + radial/tangential distortion model so results compare 1:1 with cv::solvePnP.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace zeus::calibration {

struct PinholeCamera {
  cv::Matx33d camera_matrix = cv::Matx33d::eye();
  cv::Vec<double, 5> distortion{0, 0, 0, 0, 0};  // k1 k2 p1 p2 k3
};

// Board-to-camera transform: x_cam = R(rvec) * x_board + tvec (rvec is angle-axis, radians).
struct BoardPose {
  cv::Vec3d rvec;
  cv::Vec3d tvec;
};

struct PoseFit {
  BoardPose pose;
  double rms_px = 0.0;  // reprojection error after the fit
  int iterations = 0;
  bool converged = false;
};

// Refines `initial` so the projected board corners match `observed` (pixels, same order).
PoseFit refine_board_pose(const PinholeCamera& camera, const std::vector<cv::Point3d>& corners,
                          const std::vector<cv::Point2d>& observed, const BoardPose& initial);

// Root-mean-square pixel distance between observed corners and the projected board.
double reprojection_rms(const PinholeCamera& camera, const std::vector<cv::Point3d>& corners,
                        const std::vector<cv::Point2d>& observed, const BoardPose& pose);

}  // namespace zeus::calibration
