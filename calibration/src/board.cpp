#include "zeus/calibration/board.hpp"

namespace zeus::calibration {

std::vector<cv::Point3d> board_corners(const BoardSpec& board) {
  std::vector<cv::Point3d> corners;
  corners.reserve(static_cast<std::size_t>(board.inner_cols) *
                  static_cast<std::size_t>(board.inner_rows));
  for (int row = 0; row < board.inner_rows; ++row) {
    for (int col = 0; col < board.inner_cols; ++col) {
      corners.emplace_back(col * board.square_m, row * board.square_m, 0.0);
    }
  }
  return corners;
}

}  // namespace zeus::calibration
