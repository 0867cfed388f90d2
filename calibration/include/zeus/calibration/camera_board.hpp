// The board as the camera sees it: its pose from the corners (PnP on undistorted points, so any
// of the camera models works, refined through the model itself), its plane, outline and their
// uncertainty from the corner residuals.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "zeus/calibration/board.hpp"
#include "zeus/calibration/camera_model.hpp"

namespace zeus::calibration {

struct CameraBoard {
  Eigen::Vector3d rvec = Eigen::Vector3d::Zero();  // board -> camera, angle-axis
  Eigen::Vector3d tvec = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();  // (rvec, tvec)
  std::vector<cv::Point2d> corners_px;                                           // observed
  double rms_px = 0.0;    // corner reprojection error after the fit
  double sigma_px = 0.0;  // per-coordinate noise estimate from the residuals
  // Derived, camera frame: unit normal pointing away from the camera, distance to the plane.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double distance = 0.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 4> outline{};
  double sigma_distance_m = 0.0;
  double sigma_normal_rad = 0.0;

  Eigen::Matrix3d rotation() const;
  void update_derived(const BoardSpec& board);
};

// Fails (nullopt, with `reason`) when the corners do not give a pose in front of the camera.
std::optional<CameraBoard> estimate_camera_board(const CameraModel& camera, const BoardSpec& board,
                                                 const std::vector<cv::Point2d>& corners,
                                                 std::string& reason);

double reprojection_rms(const CameraModel& camera, const BoardSpec& board,
                        const std::vector<cv::Point2d>& corners, const Eigen::Vector3d& rvec,
                        const Eigen::Vector3d& tvec);

}  // namespace zeus::calibration
