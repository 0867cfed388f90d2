// Finding the checkerboard's inner corners in an image, with sub-pixel refinement, and saying
// why when a view cannot be used.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "zeus/calibration/board.hpp"

namespace zeus::calibration {

struct CornerDetection {
  bool found = false;
  std::string reason;                // why not, when !found
  std::vector<cv::Point2d> corners;  // board_corners() order
  double sharpness_px = 0.0;         // OpenCV's edge-width estimate: larger is blurrier
};

struct DetectionOptions {
  double max_sharpness_px = 5.0;  // edges wider than this are too blurred to trust
  int border_px = 3;              // corners this close to the image edge mean a cut-off board
  int detect_width_px = 1280;     // detect on a downscaled copy this wide, refine at full size
};

CornerDetection detect_corners(const cv::Mat& image, const BoardSpec& board,
                               const DetectionOptions& options = {});

}  // namespace zeus::calibration
