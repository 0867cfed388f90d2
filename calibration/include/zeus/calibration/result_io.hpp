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
#include <optional>
#include <string>
#include <vector>

#include "zeus/calibration/acfr_estimate.hpp"
#include "zeus/calibration/extrinsics.hpp"

namespace zeus::calibration {

Eigen::Vector3d rpy_of(const Eigen::Matrix3d& rotation);  // (roll, pitch, yaw)
Eigen::Matrix3d rotation_of_rpy(double roll, double pitch, double yaw);

// The frames a transform joins: the frame_id zeusd's camera and LIDAR drivers publish (a
// driver's `frame_id:`, by default its name). A result file naming them tells zeusd which of
// its two matrices a `transforms:` entry means; empty when not known.
struct SensorFrames {
  std::string camera;
  std::string lidar;
  bool known() const { return !camera.empty() && !lidar.empty(); }
};

std::string result_to_yaml(const ExtrinsicsResult& result, const std::string& tool_version,
                           const SensorFrames& frames = {});
std::string acfr_csv(const RigidTransform& camera_lidar);

// Reads T_camera_lidar from a result file written by result_to_yaml, or an ACFR CSV (ACFR's own
// estimate from its rows, acfr_estimate.hpp), by content. Throws InputError naming file:line.
RigidTransform read_transform(const std::filesystem::path& path);
RigidTransform parse_acfr_csv(const std::string& text, const std::string& source);
std::vector<AcfrRow> parse_acfr_rows(const std::string& text, const std::string& source);
// ACFR's estimate when the file is an ACFR CSV (for saying how many rows it kept), else none.
std::optional<AcfrEstimate> read_acfr_estimate(const std::filesystem::path& path);
std::string describe(const AcfrEstimate& estimate);  // "ACFR's estimate from 40 of its 50 rows..."
// T_camera_lidar of one roll, pitch, yaw, x, y, z of T_lidar_camera (ACFR's form).
RigidTransform transform_of_acfr(const Eigen::Matrix<double, 6, 1>& rpy_xyz);
// The frames a result file names (none for an ACFR CSV or a file without them).
SensorFrames read_frames(const std::filesystem::path& path);
// What `zeus-calib capture` saved beside its pairs (DIR/frames.yaml, the streams' frame_ids);
// empty when the folder has none.
SensorFrames read_capture_frames(const std::filesystem::path& dir);
std::string capture_frames_yaml(const SensorFrames& frames);

// Minimal result file for a transform alone (zeus-calib convert).
std::string transform_to_yaml(const RigidTransform& camera_lidar, const SensorFrames& frames = {});

// zeusd's `transforms:` entry that takes its transform from `result_file` (zeusd picks the
// matrix by the file's frame names): the camera's pose in the LIDAR frame (parent LIDAR), or
// with `camera_parent` the LIDAR's pose in the camera frame. Throws InputError when the frames
// are not known.
std::string zeusd_entry(const std::filesystem::path& result_file, const SensorFrames& frames,
                        bool camera_parent = false);

}  // namespace zeus::calibration
