#include "zeus/calibration/overlay.hpp"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>
#include <optional>

namespace zeus::calibration {
namespace {

void put_label(cv::Mat& out, const std::string& text, int line, const cv::Scalar& colour) {
  const double scale = out.cols / 1600.0;
  const cv::Point at(10, static_cast<int>((40 + 40 * line) * scale));
  cv::putText(out, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0),
              static_cast<int>(4 * scale) + 1);
  cv::putText(out, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour,
              static_cast<int>(1.5 * scale) + 1);
}

std::optional<cv::Point> pixel_of(const CameraModel& camera, const Eigen::Vector3d& in_camera,
                                  const cv::Mat& out) {
  Eigen::Vector2d px;
  if (in_camera.z() <= 0.1 || std::hypot(in_camera.x(), in_camera.y()) > 3.0 * in_camera.z() ||
      !camera.project(in_camera, px)) {
    return std::nullopt;
  }
  if (px.x() < 0 || px.y() < 0 || px.x() >= out.cols || px.y() >= out.rows) return std::nullopt;
  return cv::Point(static_cast<int>(px.x()), static_cast<int>(px.y()));
}

// What the search tried on a pose whose board was not found: the camera's board outline, the
// returns near it (the region the guided search looked in, with its margin), and the segments
// set aside, each with its reason. Returns the number of legend lines drawn.
int draw_missed(cv::Mat& out, const Cloud& cloud, const CameraModel& camera,
                const RigidTransform& camera_lidar, const PoseOutcome& pose,
                const BoardSearch* search, int radius) {
  const cv::Scalar yellow(0, 255, 255), magenta(255, 0, 255), orange(0, 140, 255),
      cyan(255, 255, 0);
  int lines = 0;
  if (!pose.camera.corners_px.empty()) {
    std::vector<cv::Point> outline;
    for (const auto& corner : pose.camera.outline) {
      if (const auto px = pixel_of(camera, corner, out)) outline.push_back(*px);
    }
    if (outline.size() == 4) {
      cv::polylines(out, outline, true, yellow, 2 * radius);
    }
    // The guided search's region: within a margin of the camera's board, in and across its
    // plane (the same margin the search uses).
    const double margin = std::max(0.15, 0.05 * pose.camera.centre.norm());
    const Eigen::Matrix3d rb = pose.camera.rotation();
    const Eigen::Vector3d a = rb.transpose() * (pose.camera.outline[0] - pose.camera.tvec);
    const Eigen::Vector3d b = rb.transpose() * (pose.camera.outline[2] - pose.camera.tvec);
    const Eigen::Vector3d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
    std::size_t near = 0;
    for (const auto& p : cloud.points) {
      const Eigen::Vector3d c = camera_lidar * p;
      const Eigen::Vector3d q = rb.transpose() * (c - pose.camera.tvec);
      if (std::abs(q.z()) > margin || q.x() < lo.x() - margin || q.x() > hi.x() + margin ||
          q.y() < lo.y() - margin || q.y() > hi.y() + margin) {
        continue;
      }
      ++near;
      if (const auto px = pixel_of(camera, c, out)) {
        cv::circle(out, *px, radius + 2, magenta, 1);
      }
    }
    put_label(out,
              fmt::format("yellow: the board as the camera sees it; magenta: {} returns "
                          "within {:.2f} m",
                          near, margin),
              ++lines, yellow);
  } else {
    put_label(out, "no board in the image, so nothing to look for in the cloud", ++lines, yellow);
  }
  if (search) {
    // Every segment tried is marked; those near the camera's board also say why they were
    // not taken (the others would only clutter the picture).
    const double near_m =
        2.0 * std::max(0.5, (pose.camera.outline[2] - pose.camera.outline[0]).norm());
    auto mark = [&](const Eigen::Vector3d& centroid, const cv::Scalar& colour,
                    const std::string& why) {
      const Eigen::Vector3d c = camera_lidar * centroid;
      const auto px = pixel_of(camera, c, out);
      if (!px) return;
      cv::circle(out, *px, 3 * radius, colour, cv::FILLED);
      if (pose.camera.corners_px.empty() || (c - pose.camera.centre).norm() > near_m) return;
      cv::putText(out, why, *px + cv::Point(5 * radius, radius), cv::FONT_HERSHEY_SIMPLEX,
                  out.cols / 2400.0, colour, std::max(1, radius));
    };
    for (const auto& segment : search->rejected_segments) {
      mark(segment.centroid, orange, fmt::format("{} pts: {}", segment.points, segment.why));
    }
    for (const auto& candidate : search->candidates) {
      mark(candidate.centroid, cyan, "board-like, but not where the camera sees the board");
    }
    put_label(out,
              fmt::format("orange: {} segments set aside (why, near the board); cyan: {} "
                          "board-like ones",
                          search->rejected_segments.size(), search->candidates.size()),
              ++lines, orange);
  }
  return lines;
}

}  // namespace

cv::Mat draw_overlay(const cv::Mat& image, const Cloud& cloud, const CameraModel& camera,
                     const RigidTransform& camera_lidar, const PoseOutcome& pose,
                     const BoardSearch* search) {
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
  if (!pose.used) draw_missed(out, cloud, camera, camera_lidar, pose, search, radius);
  const std::string label =
      pose.used ? fmt::format("{}: board {} mm RMS off plane, edges {} mm, corners {:.2f} px",
                              pose.name, static_cast<int>(pose.plane_rms_m * 1e3 + 0.5),
                              static_cast<int>(pose.edge_rms_m * 1e3 + 0.5), pose.corner_rms_px)
                : fmt::format("{}: not used: {}", pose.name, pose.reason);
  put_label(out, label, 0, cv::Scalar(255, 255, 255));
  return out;
}

}  // namespace zeus::calibration
