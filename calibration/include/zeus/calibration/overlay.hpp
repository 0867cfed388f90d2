// Pictures a person checks a calibration with: the cloud projected into the image, coloured by
// range, the LIDAR board points and the detected corners on top.
#pragma once

#include <opencv2/core.hpp>

#include "zeus/calibration/camera_model.hpp"
#include "zeus/calibration/cloud_io.hpp"
#include "zeus/calibration/extrinsics.hpp"

namespace zeus::calibration {

cv::Mat draw_overlay(const cv::Mat& image, const Cloud& cloud, const CameraModel& camera,
                     const RigidTransform& camera_lidar, const PoseOutcome& pose);

}  // namespace zeus::calibration
