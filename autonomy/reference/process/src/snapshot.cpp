#include "snapshot.hpp"

#include <fmt/format.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <zeus/hal/config_error.hpp>

namespace zeus::reference::process {
namespace {

constexpr double kPxPerM = 10;
constexpr double kAheadM = 50, kBehindM = 10, kSideM = 20;
constexpr int kWidth = int(2 * kSideM * kPxPerM), kHeight = int((kAheadM + kBehindM) * kPxPerM);

cv::Point pixel(double x_forward, double y_left) {
  return {int(std::lround((kSideM - y_left) * kPxPerM)),
          int(std::lround((kAheadM - x_forward) * kPxPerM))};
}

cv::Scalar class_colour(ObjectClass c) {
  switch (c) {
    case ObjectClass::kPedestrian:
      return {0, 200, 255};  // orange
    case ObjectClass::kAnimal:
      return {255, 0, 255};  // magenta
    case ObjectClass::kVehicle:
      return {255, 160, 0};
    case ObjectClass::kUnknown:
      break;
  }
  return {200, 200, 0};  // teal
}

}  // namespace

void write_snapshot(const std::filesystem::path& file, const SnapshotInput& in) {
  cv::Mat image(kHeight, kWidth, CV_8UC3, cv::Scalar(25, 25, 25));
  const double c = std::cos(in.pose.heading), s = std::sin(in.pose.heading);
  auto to_vehicle = [&](double x, double y) {
    const double dx = x - in.pose.x, dy = y - in.pose.y;
    return cv::Point2d(c * dx + s * dy, -s * dx + c * dy);
  };
  auto at = [&](double x, double y) {
    const auto v = to_vehicle(x, y);
    return pixel(v.x, v.y);
  };
  for (int m = -int(kBehindM); m <= int(kAheadM); m += 10)
    cv::line(image, pixel(m, kSideM), pixel(m, -kSideM), {50, 50, 50});

  if (in.path) {
    std::vector<cv::Point> line;
    for (const PathPoint& p : in.path->points()) {
      const auto v = to_vehicle(p.x, p.y);
      if (v.x > -kBehindM - 5 && v.x < kAheadM + 5 && std::abs(v.y) < kSideM + 5)
        line.push_back(pixel(v.x, v.y));
    }
    if (line.size() >= 2) cv::polylines(image, line, false, {0, 140, 0}, 2);
    if (in.stop_target_s >= 0) {
      const PathPoint p = in.path->at(in.stop_target_s);
      const double nx = -std::sin(p.heading), ny = std::cos(p.heading);
      cv::line(image, at(p.x + 1.5 * nx, p.y + 1.5 * ny), at(p.x - 1.5 * nx, p.y - 1.5 * ny),
               {0, 0, 255}, 2);
    }
  }

  if (in.cloud && in.perception) {
    std::vector<bool> obstacle(in.cloud->size());
    for (std::uint32_t i : in.perception->obstacle_indices) obstacle[i] = true;
    for (std::size_t i = 0; i < in.cloud->size(); ++i) {
      const Eigen::Vector3f& p = (*in.cloud)[i];
      const cv::Point q = pixel(p.x(), p.y());
      if (q.x < 1 || q.y < 1 || q.x + 1 >= kWidth || q.y + 1 >= kHeight) continue;
      if (obstacle[i])
        cv::rectangle(image, q - cv::Point(1, 1), q + cv::Point(1, 1), {255, 255, 255}, cv::FILLED);
      else
        image.at<cv::Vec3b>(q) = cv::Vec3b(90, 90, 90);
    }
    for (std::size_t k = 0; k < in.perception->clusters.size(); ++k) {
      const Cluster& cl = in.perception->clusters[k];
      const ObjectClass cls =
          k < in.cluster_classes.size() ? in.cluster_classes[k] : ObjectClass::kUnknown;
      // Points and height beside each box: what the size heuristics saw.
      const cv::Point corner = pixel(cl.max.x(), cl.max.y()) - cv::Point(3, 3);
      cv::rectangle(image, corner, pixel(cl.min.x(), cl.min.y()) + cv::Point(3, 3),
                    class_colour(cls), 1);
      cv::putText(image, fmt::format("{} {:.1f}", cl.indices.size(), cl.max.z() - cl.min.z()),
                  corner + cv::Point(-20, -3), cv::FONT_HERSHEY_PLAIN, 0.8, class_colour(cls));
    }
  }

  for (const SnapshotTrack& st : in.tracks) {
    const Track& t = st.track;
    const cv::Point centre = at(t.state[0], t.state[1]);
    cv::circle(image, centre, 6, class_colour(t.object_class), t.confirmed ? 2 : 1);
    cv::line(image, centre, at(t.state[0] + t.state[3], t.state[1] + t.state[4]), {0, 255, 255}, 1);
    for (const Eigen::Vector3d& p : st.prediction)
      cv::circle(image, at(p.x(), p.y()), 1, {0, 255, 255}, cv::FILLED);
    cv::putText(image, std::to_string(t.id), centre + cv::Point(8, -8), cv::FONT_HERSHEY_PLAIN, 0.9,
                {220, 220, 220});
  }
  // The car: rear axle at the origin, 4.7 m long, 1.8 m wide.
  cv::rectangle(image, pixel(3.7, 0.9), pixel(-1.0, -0.9), {255, 120, 0}, 2);
  cv::putText(image, in.caption, {5, 15}, cv::FONT_HERSHEY_PLAIN, 1.0, {255, 255, 255});

  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", image, png))
    throw hal::ConfigError("cannot encode the snapshot " + file.string());
  const std::string tmp = file.string() + ".tmp";
  if (std::FILE* f = std::fopen(tmp.c_str(), "wb")) {
    const bool ok = std::fwrite(png.data(), 1, png.size(), f) == png.size();
    if (std::fclose(f) == 0 && ok) {
      std::filesystem::rename(tmp, file);
      return;
    }
  }
  throw hal::ConfigError("cannot write the snapshot " + file.string());
}

}  // namespace zeus::reference::process
