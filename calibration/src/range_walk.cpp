#include "range_walk.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace zeus::calibration {
namespace {

struct Sample {
  float intensity;
  double offset;  // along the beam from the board's plane, positive behind it
};

struct Group {
  float low = 0, high = 0;  // intensities [low, high]
  double mean = 0, variance = 0;
  std::size_t count = 0;
};

Group group_of(std::vector<Sample>::const_iterator begin, std::vector<Sample>::const_iterator end) {
  Group g;
  g.low = begin->intensity;
  g.high = (end - 1)->intensity;
  g.count = static_cast<std::size_t>(end - begin);
  for (auto it = begin; it != end; ++it) g.mean += it->offset;
  g.mean /= static_cast<double>(g.count);
  for (auto it = begin; it != end; ++it) g.variance += std::pow(it->offset - g.mean, 2);
  g.variance /= static_cast<double>(std::max<std::size_t>(g.count - 1, 1));
  return g;
}

double along_beam(const Eigen::Vector3d& p, const LidarBoard& b) {
  return (b.normal.dot(p) - b.distance) / b.normal.dot(p.normalized());
}

}  // namespace

std::string correct_range_walk(const std::vector<LidarBoard*>& boards) {
  std::vector<Sample> samples;
  for (const auto* b : boards) {
    if (b->intensity.size() != b->points.size()) return "";
    for (std::size_t i = 0; i < b->points.size(); ++i) {
      samples.push_back({b->intensity[i], along_beam(b->points[i], *b)});
    }
  }
  if (samples.size() < 500) return "";
  std::sort(samples.begin(), samples.end(),
            [](const Sample& a, const Sample& b) { return a.intensity < b.intensity; });
  const float median = samples[samples.size() / 2].intensity;
  const auto bright =
      std::lower_bound(samples.begin(), samples.end(), median,
                       [](const Sample& s, float value) { return s.intensity < value; });
  if (bright == samples.begin()) return "";
  const Group reference = group_of(bright, samples.end());
  // Groups of whole intensity values, each large enough for its mean to be measured.
  const auto low_count = static_cast<std::size_t>(bright - samples.begin());
  const std::size_t min_group = std::max<std::size_t>(100, low_count / 10);
  std::vector<Group> corrected;
  auto start = samples.cbegin();
  while (start != std::vector<Sample>::const_iterator(bright)) {
    auto end = start;
    while (end != std::vector<Sample>::const_iterator(bright) &&
           (static_cast<std::size_t>(end - start) < min_group ||
            end->intensity == (end - 1)->intensity)) {
      ++end;
    }
    // A short remainder joins the group before it.
    if (static_cast<std::size_t>(std::vector<Sample>::const_iterator(bright) - end) < min_group) {
      end = bright;
    }
    const Group g = group_of(start, end);
    const double se = std::sqrt(g.variance / static_cast<double>(g.count) +
                                reference.variance / static_cast<double>(reference.count));
    if (std::abs(g.mean - reference.mean) > 4.0 * se) {
      Group shift = g;
      shift.mean = g.mean - reference.mean;
      corrected.push_back(shift);
    }
    start = end;
  }
  if (corrected.empty()) return "";
  for (auto* b : boards) {
    for (std::size_t i = 0; i < b->points.size(); ++i) {
      for (const auto& g : corrected) {
        if (b->intensity[i] >= g.low && b->intensity[i] <= g.high) {
          b->points[i] -= g.mean * b->points[i].normalized();
        }
      }
    }
    b->rms_m = fit_plane(b->points, b->normal, b->distance, b->centroid);
  }
  std::string text;
  for (const auto& g : corrected) {
    text += fmt::format("{}intensity {:g}-{:g}: {:+.1f} mm", text.empty() ? "" : ", ", g.low,
                        g.high, g.mean * 1e3);
  }
  return fmt::format(
      "range walk: returns weaker than the median ({:g}) read off the brighter ones' plane "
      "({}); moved along their beams",
      median, text);
}

}  // namespace zeus::calibration
