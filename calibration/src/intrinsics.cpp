#include "zeus/calibration/intrinsics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "zeus/calibration/error.hpp"

namespace zeus::calibration {
namespace {

struct Solve {
  CameraModel camera;
  std::vector<double> rms;  // per used view
};

Solve solve(const std::vector<const View*>& used, const BoardSpec& board, cv::Size size,
            DistortionModel model) {
  const auto corners3 = board_corners(board);
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  for (const View* v : used) {
    object.emplace_back(corners3.begin(), corners3.end());
    image.emplace_back(v->corners.begin(), v->corners.end());
  }
  cv::Mat k = cv::Mat::eye(3, 3, CV_64F);
  cv::Mat d;
  std::vector<cv::Mat> rvecs, tvecs;
  const auto criteria =
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-10);
  Solve out;
  out.camera.width = size.width;
  out.camera.height = size.height;
  out.camera.model = model;
  if (model == DistortionModel::equidistant) {
    std::vector<std::vector<cv::Point3d>> obj_d;
    std::vector<std::vector<cv::Point2d>> img_d;
    for (const View* v : used) {
      obj_d.emplace_back(corners3.begin(), corners3.end());
      img_d.emplace_back(v->corners.begin(), v->corners.end());
    }
    d = cv::Mat::zeros(4, 1, CV_64F);
    cv::fisheye::calibrate(obj_d, img_d, size, k, d, rvecs, tvecs,
                           cv::fisheye::CALIB_RECOMPUTE_EXTRINSIC | cv::fisheye::CALIB_FIX_SKEW,
                           criteria);
    for (std::size_t i = 0; i < used.size(); ++i) {
      std::vector<cv::Point2d> projected;
      cv::fisheye::projectPoints(obj_d[i], projected, rvecs[i], tvecs[i], k, d);
      double sum = 0;
      for (std::size_t j = 0; j < projected.size(); ++j) {
        const cv::Point2d e = projected[j] - img_d[i][j];
        sum += e.dot(e);
      }
      out.rms.push_back(std::sqrt(sum / static_cast<double>(projected.size())));
    }
  } else {
    const int flags = model == DistortionModel::rational_polynomial ? cv::CALIB_RATIONAL_MODEL : 0;
    cv::calibrateCamera(object, image, size, k, d, rvecs, tvecs, flags, criteria);
    for (std::size_t i = 0; i < used.size(); ++i) {
      std::vector<cv::Point2f> projected;
      cv::projectPoints(object[i], rvecs[i], tvecs[i], k, d, projected);
      double sum = 0;
      for (std::size_t j = 0; j < projected.size(); ++j) {
        const cv::Point2f e = projected[j] - image[i][j];
        sum += e.dot(e);
      }
      out.rms.push_back(std::sqrt(sum / static_cast<double>(projected.size())));
    }
  }
  out.camera.fx = k.at<double>(0, 0);
  out.camera.fy = k.at<double>(1, 1);
  out.camera.cx = k.at<double>(0, 2);
  out.camera.cy = k.at<double>(1, 2);
  out.camera.skew = model == DistortionModel::equidistant ? 0.0 : k.at<double>(0, 1);
  std::vector<double> coeffs(d.begin<double>(), d.end<double>());
  coeffs.resize(coefficient_count(model), 0.0);
  out.camera.distortion = coeffs;
  return out;
}

}  // namespace

IntrinsicsResult calibrate_intrinsics(std::vector<View> views, const BoardSpec& board,
                                      cv::Size image_size, const IntrinsicsOptions& options) {
  board.validate();
  const std::size_t n_corners = static_cast<std::size_t>(board.cols * board.rows);
  for (auto& v : views) {
    if (v.rejected.empty() && v.corners.size() != n_corners) {
      v.rejected = fmt::format("{} corners, the board has {}", v.corners.size(), n_corners);
    }
  }
  IntrinsicsResult result;
  for (int round = 0; round < 3; ++round) {
    std::vector<const View*> used;
    std::vector<View*> used_mut;
    for (auto& v : views) {
      if (v.rejected.empty()) {
        used.push_back(&v);
        used_mut.push_back(&v);
      }
    }
    if (static_cast<int>(used.size()) < options.min_views) {
      std::string reasons;
      for (const auto& v : views) {
        if (!v.rejected.empty()) reasons += fmt::format("\n  {}: {}", v.name, v.rejected);
      }
      throw InputError(fmt::format("intrinsics: {} usable views, at least {} needed{}", used.size(),
                                   options.min_views, reasons));
    }
    Solve s;
    try {
      s = solve(used, board, image_size, options.model);
    } catch (const cv::Exception& e) {
      throw InputError(
          fmt::format("intrinsics: the solver failed ({}); add views that tilt "
                      "the board and cover the image",
                      e.msg));
    }
    std::vector<double> sorted = s.rms;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted[sorted.size() / 2];
    bool rejected_any = false;
    double sum_sq = 0;
    for (std::size_t i = 0; i < used_mut.size(); ++i) {
      used_mut[i]->rms_px = s.rms[i];
      sum_sq += s.rms[i] * s.rms[i];
      if (s.rms[i] > options.outlier_factor * median && s.rms[i] > options.outlier_min_px) {
        used_mut[i]->rejected =
            fmt::format("outlier residual ({:.2f} px RMS, median {:.2f} px)", s.rms[i], median);
        rejected_any = true;
      }
    }
    result.camera = s.camera;
    result.rms_px = std::sqrt(sum_sq / static_cast<double>(used.size()));
    result.used = static_cast<int>(used.size());
    if (!rejected_any) break;
  }
  result.views = std::move(views);
  return result;
}

cv::Mat coverage_image(const std::vector<View>& views, cv::Size size) {
  cv::Mat img(size, CV_8UC3, cv::Scalar(32, 32, 32));
  constexpr int kCells = 8;
  std::vector<int> counts(kCells * kCells, 0);
  for (const auto& v : views) {
    if (!v.rejected.empty()) continue;
    for (const auto& p : v.corners) {
      const int cx = std::clamp(static_cast<int>(p.x * kCells / size.width), 0, kCells - 1);
      const int cy = std::clamp(static_cast<int>(p.y * kCells / size.height), 0, kCells - 1);
      ++counts[static_cast<std::size_t>(cy * kCells + cx)];
    }
  }
  for (int cy = 0; cy < kCells; ++cy) {
    for (int cx = 0; cx < kCells; ++cx) {
      const cv::Rect cell(cx * size.width / kCells, cy * size.height / kCells, size.width / kCells,
                          size.height / kCells);
      const int n = counts[static_cast<std::size_t>(cy * kCells + cx)];
      // Empty cells red, covered cells shading to green.
      const cv::Scalar colour =
          n == 0 ? cv::Scalar(0, 0, 120) : cv::Scalar(0, std::min(60 + n * 4, 160), 0);
      cv::rectangle(img, cell, colour, cv::FILLED);
      cv::rectangle(img, cell, cv::Scalar(80, 80, 80), 1);
      cv::putText(img, std::to_string(n), cell.tl() + cv::Point(6, 24), cv::FONT_HERSHEY_SIMPLEX,
                  0.7, cv::Scalar(255, 255, 255), 1);
    }
  }
  for (const auto& v : views) {
    if (!v.rejected.empty()) continue;
    for (const auto& p : v.corners) cv::circle(img, p, 3, cv::Scalar(255, 255, 0), cv::FILLED);
  }
  return img;
}

}  // namespace zeus::calibration
