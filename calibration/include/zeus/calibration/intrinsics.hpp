// Intrinsic calibration from checkerboard views: OpenCV's calibrateCamera (pinhole models) or
// fisheye::calibrate, with per-view errors, rejected views and their reasons.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "zeus/calibration/board.hpp"
#include "zeus/calibration/camera_model.hpp"

namespace zeus::calibration {

struct View {
  std::string name;
  std::vector<cv::Point2d> corners;  // empty: not usable
  std::string rejected;              // reason, empty while usable
  double rms_px = 0.0;               // after calibration
};

struct IntrinsicsOptions {
  DistortionModel model = DistortionModel::plumb_bob;
  // A view whose RMS error exceeds both this multiple of the median and `outlier_min_px` is
  // rejected and the camera calibrated again without it.
  double outlier_factor = 3.0;
  double outlier_min_px = 1.0;
  int min_views = 3;
};

struct IntrinsicsResult {
  CameraModel camera;
  std::vector<View> views;  // all of them, rejected ones with their reason
  double rms_px = 0.0;      // over the views used
  int used = 0;
};

// Throws InputError when fewer than options.min_views views are usable.
IntrinsicsResult calibrate_intrinsics(std::vector<View> views, const BoardSpec& board,
                                      cv::Size image_size, const IntrinsicsOptions& options);

// Every used view's corners drawn on the image area, with a grid of how many corners fell in
// each cell: where the calibration is supported by data and where it is extrapolated.
cv::Mat coverage_image(const std::vector<View>& views, cv::Size image_size);

}  // namespace zeus::calibration
