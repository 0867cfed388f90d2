// Reading and writing intrinsics in the formats users already have:
//   ros         camera_calibration_parsers YAML (image_width, camera_matrix: {rows, cols, data}...)
//   camera_info a sensor_msgs/CameraInfo message as YAML (width, height, distortion_model, D, K...)
//   opencv      OpenCV FileStorage YAML (%YAML:1.0, !!opencv-matrix)
//   kalibr      a Kalibr camchain entry (cam0: camera_model, intrinsics, distortion_coeffs...)
#pragma once

#include <filesystem>
#include <string>

#include "zeus/calibration/camera_model.hpp"

namespace zeus::calibration {

enum class CameraFormat { ros, camera_info, opencv, kalibr };

CameraFormat parse_camera_format(const std::string& name);
const char* to_string(CameraFormat format);

// Detects the format from the text. `entry` picks a camera in a multi-camera camchain.
CameraModel parse_camera(const std::string& text, const std::string& source,
                         const std::string& entry = "");
CameraModel read_camera(const std::filesystem::path& path, const std::string& entry = "");
CameraFormat detect_camera_format(const std::string& text, const std::string& source);

// Throws InputError when the format cannot hold the model (Kalibr has no k3 or rational).
std::string write_camera(const CameraModel& camera, CameraFormat format);

}  // namespace zeus::calibration
