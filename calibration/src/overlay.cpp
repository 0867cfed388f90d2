#include "zeus/calibration/overlay.hpp"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

namespace zeus::calibration {

cv::Mat draw_overlay(const cv::Mat& image, const Cloud& cloud, const CameraModel& camera,
                     const RigidTransform& camera_lidar, const PoseOutcome& pose) {
  cv::Mat out;
  if (image.channels() == 1) {
    cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  } else {
    out = image.clone();
  }
  // Range colours: 256 steps of OpenCV's JET map from 0 to the farthest visible point.
  cv::Mat ramp(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(i) = static_cast<std::uint8_t>(i);
  cv::Mat colours;
  cv::applyColorMap(ramp, colours, cv::COLORMAP_JET);
  std::vector<std::pair<Eigen::Vector2d, double>> visible;
  double far = 1.0;
  for (const auto& p : cloud.points) {
    const Eigen::Vector3d c = camera_lidar * p;
    // Points far outside the field of view can wrap around in a distortion polynomial.
    if (c.z() <= 0.1 || std::hypot(c.x(), c.y()) > 3.0 * c.z()) continue;
    Eigen::Vector2d px;
    if (!camera.project(c, px)) continue;
    if (px.x() < 0 || px.y() < 0 || px.x() >= out.cols || px.y() >= out.rows) continue;
    visible.emplace_back(px, c.norm());
    far = std::max(far, c.norm());
  }
  const int radius = std::max(1, out.cols / 640);
  for (const auto& [px, range] : visible) {
    const int k = std::clamp(static_cast<int>(255.0 * range / far), 0, 255);
    const auto col = colours.at<cv::Vec3b>(k);
    cv::circle(out, cv::Point(static_cast<int>(px.x()), static_cast<int>(px.y())), radius,
               cv::Scalar(col[0], col[1], col[2]), cv::FILLED);
  }
  for (const auto& p : pose.lidar.points) {
    Eigen::Vector2d px;
    if (camera.project(camera_lidar * p, px)) {
      cv::circle(out, cv::Point(static_cast<int>(px.x()), static_cast<int>(px.y())), radius + 2,
                 cv::Scalar(255, 255, 255), 1);
    }
  }
  for (const auto& c : pose.camera.corners_px) {
    cv::drawMarker(out, c, cv::Scalar(0, 255, 0), cv::MARKER_CROSS, 8 * radius, 1);
  }
  const std::string label =
      pose.used ? fmt::format("{}: board {} mm RMS off plane, edges {} mm, corners {:.2f} px",
                              pose.name, static_cast<int>(pose.plane_rms_m * 1e3 + 0.5),
                              static_cast<int>(pose.edge_rms_m * 1e3 + 0.5), pose.corner_rms_px)
                : fmt::format("{}: not used: {}", pose.name, pose.reason);
  const double scale = out.cols / 1600.0;
  cv::putText(out, label, cv::Point(10, static_cast<int>(40 * scale)), cv::FONT_HERSHEY_SIMPLEX,
              scale, cv::Scalar(0, 0, 0), static_cast<int>(4 * scale) + 1);
  cv::putText(out, label, cv::Point(10, static_cast<int>(40 * scale)), cv::FONT_HERSHEY_SIMPLEX,
              scale, cv::Scalar(255, 255, 255), static_cast<int>(1.5 * scale) + 1);
  return out;
}

}  // namespace zeus::calibration
