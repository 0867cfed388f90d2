// The simulated car's sensor rig: the LIDAR's model, calibration and mounting
// (T_vehicle_lidar), the camera's intrinsics and its extrinsics to the LIDAR in the format
// zeus-calib writes (T_camera_lidar, directly or from its extrinsics file), and the GNSS
// antenna's place. A deliberately wrong T_camera_lidar simulates a mis-calibrated rig. Read
// with hal's strict reader; docs/sim.md ("The sensor rig").
#pragma once

#include <filesystem>
#include <string>

#include "zeus/sim_world/camera_renderer.hpp"
#include "zeus/sim_world/lidar_renderer.hpp"

namespace zeus::sim_world {

struct CameraSetup {
  CameraRig rig;
  double rate_hz = 15;
  int jpeg_quality = 85;
};

struct SensorRig {
  LidarRig lidar;
  CameraSetup camera;
  Vec3 gnss_antenna{0, 0, 1.6};  // vehicle frame
};

// VLP-16 on the roof 1.9 m up, a 1280x720 camera looking forward 1.5 m up, antenna on the roof.
SensorRig default_rig();
// Throws hal::ConfigError (file:line:col: key: problem); lidar::CalibrationError for a bad
// LIDAR calibration file.
SensorRig load_rig(const std::filesystem::path& path);
SensorRig parse_rig(const std::string& yaml, const std::filesystem::path& file);

// 4x4 row-major rigid transform <-> Pose (the rotation must be orthonormal within 1e-6).
Pose pose_of_rows(const double (&m)[4][4]);

}  // namespace zeus::sim_world
