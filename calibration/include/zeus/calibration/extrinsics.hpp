// Camera-LIDAR extrinsics from board poses seen by both: the board matched between the two
// sensors without hand-cropping, a closed-form start from the planes (Unnikrishnan & Hebert:
// rotation from the normals by SVD, translation by least squares on the plane distances), then
// a Ceres refinement of the extrinsic and every board pose together, with its covariance.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "zeus/calibration/board.hpp"
#include "zeus/calibration/camera_board.hpp"
#include "zeus/calibration/camera_model.hpp"
#include "zeus/calibration/cloud_io.hpp"
#include "zeus/calibration/lidar_board.hpp"

namespace zeus::calibration {

// p_camera = rotation * p_lidar + translation (T_camera_lidar).
struct RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  RigidTransform inverse() const {
    return {rotation.transpose(), -rotation.transpose() * translation};
  }
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return rotation * p + translation; }
  Eigen::Matrix4d matrix() const;
};

struct PlanePair {
  Eigen::Vector3d camera_normal;  // unit, away from the camera
  double camera_distance;
  Eigen::Vector3d lidar_normal;  // unit, away from the LIDAR
  double lidar_distance;
};

// Needs three planes whose normals are not all parallel to one plane; returns false if not.
bool planes_closed_form(const std::vector<PlanePair>& planes, RigidTransform& out);

struct PoseInput {
  std::string name;
  bool camera_ok = false;
  CameraBoard camera;
  Cloud cloud;
  BoardSearch search;
  std::string skipped;  // set when the image or cloud could not be read or used
};

struct PoseOutcome {
  std::string name;
  bool used = false;
  std::string reason;  // why not used
  std::string how;     // "segmented" (found alone) or "guided" (found where the camera saw it)
  CameraBoard camera;
  LidarBoard lidar;
  double plane_rms_m = 0, plane_mean_m = 0, edge_rms_m = 0, corner_rms_px = 0;
};

struct ExtrinsicsOptions {
  BoardSearchOptions search;
  int min_poses = 3;
  double edge_sigma_m = 0.02;
  bool use_edges = true;
  double max_baseline_m = 2.0;  // camera-LIDAR distance bound used only to match boards
  // Trustworthy only within these bounds: the 1-sigma, the mean corner reprojection error, and
  // every pose's LIDAR board offset from the camera's plane.
  double max_sigma_deg = 0.5;
  double max_sigma_mm = 20.0;
  double max_corner_px = 1.0;
  double max_plane_offset_mm = 20.0;
};

struct ExtrinsicsResult {
  RigidTransform camera_lidar;  // T_camera_lidar
  // 1-sigma covariance: rotation (rad, small angles about the camera axes, applied on the
  // left), then t_camera_lidar (m).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  // The same for T_lidar_camera: rotation about the LIDAR axes, then t_lidar_camera.
  Eigen::Matrix<double, 6, 6> covariance_lidar_camera = Eigen::Matrix<double, 6, 6>::Zero();
  std::vector<PoseOutcome> poses;
  std::vector<std::string> warnings;
  int used = 0;
  int segmented = 0;  // boards found by segmentation alone
  double mean_corner_rms_px = 0;
  std::string range_walk;  // the intensity-dependent range error taken out, if any
  // Trustworthy: at least min_poses poses, the covariance computed, no observability warning,
  // and the 1-sigma, corner error and board offsets within the options' bounds. `trust` is the
  // one line that says so, or which of these failed.
  bool trustworthy = false;
  std::string trust;
  Eigen::Vector3d sigma_rotation_deg() const;
  Eigen::Vector3d sigma_translation_mm() const;
};

// Throws InputError when fewer than options.min_poses poses can be used (with each reason).
ExtrinsicsResult calibrate_extrinsics(std::vector<PoseInput>& poses, const CameraModel& camera,
                                      const BoardSpec& board, const ExtrinsicsOptions& options);

// Residuals of a fixed extrinsic on new poses (zeus-calib check): boards are found where the
// camera puts them, nothing is re-estimated but the board poses' own corner fit.
std::vector<PoseOutcome> score_extrinsics(std::vector<PoseInput>& poses, const CameraModel& camera,
                                          const BoardSpec& board,
                                          const RigidTransform& camera_lidar,
                                          const ExtrinsicsOptions& options);

}  // namespace zeus::calibration
