#include "zeus/calibration/corners.hpp"

#include <fmt/format.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace zeus::calibration {

CornerDetection detect_corners(const cv::Mat& image, const BoardSpec& board,
                               const DetectionOptions& options) {
  CornerDetection out;
  if (image.empty()) {
    out.reason = "empty image";
    return out;
  }
  cv::Mat gray;
  if (image.channels() == 1) {
    gray = image;
  } else {
    cv::cvtColor(image, gray, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  }
  if (gray.depth() != CV_8U) gray.convertTo(gray, CV_8U, gray.depth() == CV_16U ? 1.0 / 256 : 1.0);
  const cv::Size pattern(board.cols, board.rows);
  // Detection on a smaller copy is several times faster; the corners are refined at full size.
  double scale = 1.0;
  cv::Mat small = gray;
  if (options.detect_width_px > 0 && gray.cols > options.detect_width_px) {
    scale = static_cast<double>(options.detect_width_px) / gray.cols;
    cv::resize(gray, small, cv::Size(), scale, scale, cv::INTER_AREA);
  }
  std::vector<cv::Point2f> found;
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (!cv::findChessboardCorners(small, pattern, found, flags)) {
    out.reason =
        fmt::format("no {}x{} chessboard found (board not fully visible?)", board.cols, board.rows);
    return out;
  }
  for (auto& p : found) p *= static_cast<float>(1.0 / scale);
  // The search window spans a fraction of the smallest corner spacing so it never reaches the
  // neighbouring corner.
  double spacing = 1e9;
  for (int r = 0; r < board.rows; ++r) {
    for (int c = 0; c + 1 < board.cols; ++c) {
      const auto i = static_cast<std::size_t>(r * board.cols + c);
      spacing = std::min(spacing, static_cast<double>(cv::norm(found[i + 1] - found[i])));
    }
  }
  const int window = std::clamp(static_cast<int>(spacing * 0.3), 2, 15);
  cv::cornerSubPix(gray, found, cv::Size(window, window), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 50, 0.001));
  for (const auto& p : found) {
    const double border = options.border_px;
    if (p.x < border || p.y < border || p.x > gray.cols - 1 - border ||
        p.y > gray.rows - 1 - border) {
      out.reason = "board not fully visible (corners at the image border)";
      return out;
    }
  }
  const cv::Scalar sharp = cv::estimateChessboardSharpness(gray, pattern, found);
  out.sharpness_px = sharp[0];
  if (out.sharpness_px > options.max_sharpness_px) {
    out.reason = fmt::format("blurred (edge width {:.1f} px > {:.1f} px)", out.sharpness_px,
                             options.max_sharpness_px);
    return out;
  }
  out.corners.assign(found.begin(), found.end());
  out.found = true;
  return out;
}

}  // namespace zeus::calibration
