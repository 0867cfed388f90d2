// The checkerboard target: its inner corners, its squares and the backing board they sit on.
#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

namespace zeus::calibration {

// Board frame: origin at the first inner corner OpenCV reports, x along the first count
// (`cols`), y along the second (`rows`), z into the board. Sizes are in metres.
struct BoardSpec {
  int cols = 0;             // inner corners along x
  int rows = 0;             // inner corners along y
  double square_m = 0.0;    // edge of one square
  double size_x_m = 0.0;    // backing board along x (0: the pattern's own outline)
  double size_y_m = 0.0;    // backing board along y
  double offset_x_m = 0.0;  // the pattern's centre minus the board's centre, along x
  double offset_y_m = 0.0;  // ... along y

  // Throws InputError naming the first impossible value (pattern larger than its board...).
  void validate() const;
  double width_x() const;  // effective board extent along x (size_x_m or the pattern outline)
  double width_y() const;
  double diagonal() const;
  double area() const { return width_x() * width_y(); }
  // Board centre in the board frame.
  Eigen::Vector2d centre() const;
  // The backing board's four outline corners (board frame, z = 0), counter-clockwise.
  std::array<Eigen::Vector3d, 4> outline() const;
  std::string describe() const;
};

// Inner corners row by row (x fastest), z = 0, in the order cv::findChessboardCorners reports.
std::vector<cv::Point3d> board_corners(const BoardSpec& board);

// "7x5" -> {7, 5}; "0.85x0.61" -> {0.85, 0.61}. Throws InputError naming `what`.
std::pair<int, int> parse_count_pair(const std::string& text, const std::string& what);
std::pair<double, double> parse_size_pair(const std::string& text, const std::string& what);

// YAML with exactly the keys: inner_corners: [cols, rows], square_size_m, and optionally
// board_size_m: [x, y], pattern_offset_m: [x, y]. Unknown keys are errors.
BoardSpec load_board_yaml(const std::filesystem::path& path);
std::string board_to_yaml(const BoardSpec& board);

}  // namespace zeus::calibration
