#include "zeus/calibration/camera_model.hpp"

#include <fmt/format.h>

#include <opencv2/calib3d.hpp>

#include "zeus/calibration/error.hpp"

namespace zeus::calibration {

DistortionModel parse_distortion_model(const std::string& name) {
  if (name == "plumb_bob" || name == "radtan") return DistortionModel::plumb_bob;
  if (name == "rational_polynomial" || name == "rational") {
    return DistortionModel::rational_polynomial;
  }
  if (name == "equidistant" || name == "fisheye") return DistortionModel::equidistant;
  throw InputError(fmt::format(
      "distortion model: unknown ({}); expected plumb_bob, rational_polynomial or equidistant",
      name));
}

const char* to_string(DistortionModel model) {
  switch (model) {
    case DistortionModel::plumb_bob:
      return "plumb_bob";
    case DistortionModel::rational_polynomial:
      return "rational_polynomial";
    case DistortionModel::equidistant:
      return "equidistant";
  }
  return "?";
}

std::size_t coefficient_count(DistortionModel model) {
  switch (model) {
    case DistortionModel::plumb_bob:
      return 5;
    case DistortionModel::rational_polynomial:
      return 8;
    case DistortionModel::equidistant:
      return 4;
  }
  return 0;
}

void CameraModel::validate(const std::string& source) const {
  if (width <= 0 || height <= 0) {
    throw InputError(fmt::format("{}: image size must be positive ({}x{})", source, width, height));
  }
  if (!(fx > 0) || !(fy > 0)) {
    throw InputError(
        fmt::format("{}: focal lengths must be positive (fx {}, fy {})", source, fx, fy));
  }
  if (distortion.size() != coefficient_count(model)) {
    throw InputError(fmt::format("{}: {} needs {} distortion coefficients, found {}", source,
                                 to_string(model), coefficient_count(model), distortion.size()));
  }
}

bool CameraModel::project(const Eigen::Vector3d& point, Eigen::Vector2d& pixel) const {
  const double k[5] = {fx, fy, cx, cy, skew};
  return project_point(model, k, distortion.data(), point.data(), pixel.data());
}

std::vector<cv::Point2d> CameraModel::undistort_normalised(
    const std::vector<cv::Point2d>& pixels) const {
  std::vector<cv::Point2d> out;
  if (pixels.empty()) return out;
  const cv::Mat k(camera_matrix());
  if (model == DistortionModel::equidistant) {
    cv::fisheye::undistortPoints(pixels, out, k, cv::Mat(distortion));
  } else {
    cv::undistortPoints(
        pixels, out, k, cv::Mat(distortion), cv::noArray(), cv::noArray(),
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-10));
  }
  return out;
}

}  // namespace zeus::calibration
