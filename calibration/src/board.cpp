#include "zeus/calibration/board.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "yaml_lists.hpp"
#include "zeus/calibration/error.hpp"

namespace zeus::calibration {

void BoardSpec::validate() const {
  if (cols < 2 || rows < 2) {
    throw InputError(fmt::format("board: inner corners must be at least 2x2 ({}x{})", cols, rows));
  }
  if (cols == rows) {
    // A square pattern has no preferred x axis: OpenCV may report it transposed.
    throw InputError(
        fmt::format("board: inner corners must differ in the two directions ({}x{})", cols, rows));
  }
  if (!(square_m > 0.0) || square_m > 1.0) {
    throw InputError(fmt::format("board: square size must be in (0, 1] m ({})", square_m));
  }
  const double pattern_x = (cols + 1) * square_m;
  const double pattern_y = (rows + 1) * square_m;
  if ((size_x_m != 0.0 || size_y_m != 0.0) &&
      (size_x_m + 1e-9 < pattern_x - 2 * std::abs(offset_x_m) ||
       size_y_m + 1e-9 < pattern_y - 2 * std::abs(offset_y_m))) {
    throw InputError(fmt::format(
        "board: backing board {:.3f}x{:.3f} m is smaller than the {}x{} pattern of {:.3f} m "
        "squares ({:.3f}x{:.3f} m); give the board size in the order of the inner corners",
        size_x_m, size_y_m, cols, rows, square_m, pattern_x, pattern_y));
  }
  if (size_x_m < 0.0 || size_y_m < 0.0) throw InputError("board: board size must be positive");
}

double BoardSpec::width_x() const {
  return size_x_m > 0.0 ? size_x_m : (cols + 1) * square_m;
}
double BoardSpec::width_y() const {
  return size_y_m > 0.0 ? size_y_m : (rows + 1) * square_m;
}
double BoardSpec::diagonal() const {
  return std::hypot(width_x(), width_y());
}

Eigen::Vector2d BoardSpec::centre() const {
  const Eigen::Vector2d pattern_centre((cols - 1) * square_m / 2.0, (rows - 1) * square_m / 2.0);
  return pattern_centre - Eigen::Vector2d(offset_x_m, offset_y_m);
}

std::array<Eigen::Vector3d, 4> BoardSpec::outline() const {
  const Eigen::Vector2d c = centre();
  const double hx = width_x() / 2.0;
  const double hy = width_y() / 2.0;
  return {Eigen::Vector3d(c.x() - hx, c.y() - hy, 0), Eigen::Vector3d(c.x() + hx, c.y() - hy, 0),
          Eigen::Vector3d(c.x() + hx, c.y() + hy, 0), Eigen::Vector3d(c.x() - hx, c.y() + hy, 0)};
}

std::string BoardSpec::describe() const {
  return fmt::format("{}x{} inner corners, {:.1f} mm squares, board {:.0f}x{:.0f} mm", cols, rows,
                     square_m * 1e3, width_x() * 1e3, width_y() * 1e3);
}

std::vector<cv::Point3d> board_corners(const BoardSpec& board) {
  std::vector<cv::Point3d> corners;
  corners.reserve(static_cast<std::size_t>(board.cols) * static_cast<std::size_t>(board.rows));
  for (int row = 0; row < board.rows; ++row) {
    for (int col = 0; col < board.cols; ++col) {
      corners.emplace_back(col * board.square_m, row * board.square_m, 0.0);
    }
  }
  return corners;
}

namespace {

template <typename T>
std::pair<T, T> parse_pair(const std::string& text, const std::string& what) {
  const auto x = text.find_first_of("xX,");
  if (x == std::string::npos) {
    throw InputError(fmt::format("{}: expected AxB ({})", what, text));
  }
  std::istringstream a(text.substr(0, x));
  std::istringstream b(text.substr(x + 1));
  T first{};
  T second{};
  if (!(a >> first) || !(b >> second) || !a.eof() || !b.eof()) {
    throw InputError(fmt::format("{}: expected AxB ({})", what, text));
  }
  return {first, second};
}

}  // namespace

std::pair<int, int> parse_count_pair(const std::string& text, const std::string& what) {
  return parse_pair<int>(text, what);
}
std::pair<double, double> parse_size_pair(const std::string& text, const std::string& what) {
  return parse_pair<double>(text, what);
}

BoardSpec load_board_yaml(const std::filesystem::path& path) {
  const std::string src = path.string();
  hal::YamlMap doc = yaml_document(hal::read_config_file(path), src);
  BoardSpec board;
  doc.require("inner_corners");
  const auto corners = doc.list("inner_corners");
  const auto inner = yaml_numbers(*corners, 2);
  for (std::size_t i = 0; i < 2; ++i) {
    if (inner[i] != std::floor(inner[i])) corners->fail(i, "expected an integer");
  }
  board.cols = static_cast<int>(inner[0]);
  board.rows = static_cast<int>(inner[1]);
  doc.require("square_size_m");
  doc.number("square_size_m", board.square_m);
  if (const auto size = yaml_numbers(doc, "board_size_m", 2)) {
    board.size_x_m = (*size)[0];
    board.size_y_m = (*size)[1];
  }
  if (const auto offset = yaml_numbers(doc, "pattern_offset_m", 2)) {
    board.offset_x_m = (*offset)[0];
    board.offset_y_m = (*offset)[1];
  }
  doc.finish();
  try {
    board.validate();
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", src, e.what()));
  }
  return board;
}

std::string board_to_yaml(const BoardSpec& board) {
  return fmt::format(
      "inner_corners: [{}, {}]\nsquare_size_m: {}\nboard_size_m: [{}, {}]\n"
      "pattern_offset_m: [{}, {}]\n",
      board.cols, board.rows, board.square_m, board.width_x(), board.width_y(), board.offset_x_m,
      board.offset_y_m);
}

}  // namespace zeus::calibration
