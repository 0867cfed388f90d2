// The checkerboard target: where its inner corners are in the board's own frame.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace zeus::calibration {

struct BoardSpec {
  int inner_cols = 7;       // inner corners along the board's x axis
  int inner_rows = 5;       // inner corners along the board's y axis
  double square_m = 0.095;  // edge of one square
};

// Inner corners row by row (x fastest), z = 0, in the order cv::findChessboardCorners reports.
std::vector<cv::Point3d> board_corners(const BoardSpec& board);

}  // namespace zeus::calibration
