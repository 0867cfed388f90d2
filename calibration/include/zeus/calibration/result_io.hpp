// The extrinsic result file and the other forms a transform travels in.
//
// Conventions (also in docs/calibration.md):
//   T_camera_lidar maps LIDAR points into the camera frame: p_camera = T_camera_lidar * p_lidar.
//     In ROS tf terms it is the pose of the LIDAR frame in the camera frame (parent camera,
//     child LIDAR). T_lidar_camera is its inverse.
//   Quaternions are written (x, y, z, w), the key says so.
//   roll/pitch/yaw: R = Rz(yaw) * Ry(pitch) * Rx(roll) (tf2's setRPY, fixed axes X, Y, Z).
//   ACFR's CSV "roll,pitch,yaw,x,y,z" is T_lidar_camera in that form: rotation of camera
//     vectors into the LIDAR frame and the camera's origin in LIDAR coordinates.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "zeus/calibration/extrinsics.hpp"

namespace zeus::calibration {

Eigen::Vector3d rpy_of(const Eigen::Matrix3d& rotation);  // (roll, pitch, yaw)
Eigen::Matrix3d rotation_of_rpy(double roll, double pitch, double yaw);

std::string result_to_yaml(const ExtrinsicsResult& result, const std::string& tool_version);
std::string acfr_csv(const RigidTransform& camera_lidar);

// Reads T_camera_lidar from a result file written by result_to_yaml, or an ACFR CSV (the mean
// of its rows), by content. Throws InputError naming file:line.
RigidTransform read_transform(const std::filesystem::path& path);
RigidTransform parse_acfr_csv(const std::string& text, const std::string& source);

// Minimal result file for a transform alone (zeus-calib convert).
std::string transform_to_yaml(const RigidTransform& camera_lidar);

}  // namespace zeus::calibration
