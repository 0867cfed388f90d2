#include "zeus/calibration/capture.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "zeus/calibration/error.hpp"

namespace zeus::calibration {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::map<std::pair<int, int>, std::pair<double, int>> cells(const Cloud& c) {
  std::map<std::pair<int, int>, std::pair<double, int>> out;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const auto& p = c.points[i];
    const int azimuth = static_cast<int>(std::floor(std::atan2(p.y(), p.x()) / kDeg));
    const int row =
        c.has_ring() ? c.ring[i]
                     : static_cast<int>(std::floor(std::atan2(p.z(), p.head<2>().norm()) / kDeg));
    auto& cell = out[{row, azimuth}];
    cell.first += p.norm();
    ++cell.second;
  }
  return out;
}

}  // namespace

bool corners_agree(const std::vector<cv::Point2d>& a, const std::vector<cv::Point2d>& b,
                   double pixels) {
  if (a.empty() || a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (cv::norm(a[i] - b[i]) > pixels) return false;
  }
  return true;
}

bool clouds_agree(const Cloud& a, const Cloud& b, double range_m, std::size_t max_changed,
                  std::string& why) {
  const auto ca = cells(a), cb = cells(b);
  std::size_t shared = 0, changed = 0;
  for (const auto& [key, cell] : ca) {
    const auto other = cb.find(key);
    if (other == cb.end()) continue;
    ++shared;
    const double ra = cell.first / cell.second, rb = other->second.first / other->second.second;
    if (std::abs(ra - rb) > range_m) ++changed;
  }
  why =
      fmt::format("{} of {} cells changed by more than {:.0f} mm", changed, shared, range_m * 1e3);
  return shared > 0 && changed <= max_changed;
}

std::vector<std::string> missing_poses(const std::vector<CameraBoard>& boards) {
  std::vector<std::string> missing;
  if (boards.empty()) return {"any board: hold it still in front of both sensors"};
  std::vector<double> distances;
  bool left = false, right = false, turned_left = false, turned_right = false, tilted_up = false,
       tilted_down = false;
  const double lateral = std::sin(10 * kDeg), tilt = std::sin(15 * kDeg);
  for (const auto& b : boards) {
    distances.push_back(b.centre.norm());
    const double x = b.centre.x() / b.centre.z();
    left |= x < -lateral;
    right |= x > lateral;
    turned_left |= b.normal.x() < -tilt;
    turned_right |= b.normal.x() > tilt;
    tilted_up |= b.normal.y() < -tilt;
    tilted_down |= b.normal.y() > tilt;
  }
  const auto [near, far] = std::minmax_element(distances.begin(), distances.end());
  if (*far - *near < 0.5 * *near) {
    missing.push_back(fmt::format(
        "near and far: all boards are at {:.1f}-{:.1f} m; add one nearer and one farther", *near,
        *far));
  }
  if (!left) missing.push_back("left: a board left of the image centre");
  if (!right) missing.push_back("right: a board right of the image centre");
  if (!turned_left || !turned_right) {
    missing.push_back(
        fmt::format("turned about the vertical axis by 20-40 deg ({})",
                    !turned_left && !turned_right ? "both ways" : "the other way too"));
  }
  if (!tilted_up || !tilted_down) {
    missing.push_back(
        fmt::format("tilted about the horizontal axis by 20-40 deg ({})",
                    !tilted_up && !tilted_down ? "forward and back" : "the other way too"));
  }
  return missing;
}

void save_pair(const std::filesystem::path& dir, const std::string& name, const cv::Mat& image,
               const Cloud& cloud) {
  std::filesystem::create_directories(dir);
  const auto png = dir / (name + ".png");
  if (!cv::imwrite(png.string(), image)) {
    throw InputError(fmt::format("{}: cannot write", png.string()));
  }
  save_pcd(cloud, dir / (name + ".pcd"));
}

}  // namespace zeus::calibration
