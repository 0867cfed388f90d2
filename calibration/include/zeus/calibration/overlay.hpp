// Pictures a person checks a calibration with: the cloud projected into the image, coloured by
// range, the LIDAR board points and the detected corners on top. For a pose whose board was not
// found in the cloud, what was tried: the board where the camera sees it (yellow), the returns
// there (magenta), and each segment the search set aside with its reason (orange).
#pragma once

#include <opencv2/core.hpp>

#include "zeus/calibration/camera_model.hpp"
#include "zeus/calibration/cloud_io.hpp"
#include "zeus/calibration/extrinsics.hpp"

namespace zeus::calibration {

cv::Mat draw_overlay(const cv::Mat& image, const Cloud& cloud, const CameraModel& camera,
                     const RigidTransform& camera_lidar, const PoseOutcome& pose,
                     const BoardSearch* search = nullptr);

}  // namespace zeus::calibration
