#include "zeus/calibration/lidar_board.hpp"

#include <fmt/format.h>
#include <pcl/console/print.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "zeus/calibration/euclidean_clusters.hpp"
#include "zeus/calibration/plane_ransac.hpp"

namespace zeus::calibration {
namespace {

using Indices = std::vector<int>;

double neighbour_angle(const Cloud& cloud, const BoardSearchOptions& options) {
  if (options.neighbour_angle_rad > 0) return options.neighbour_angle_rad;
  if (!cloud.has_ring()) return 0.06;
  // Mean elevation of each ring, then the widest gap between consecutive rings.
  std::map<int, std::pair<double, int>> sums;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const auto& p = cloud.points[i];
    auto& s = sums[cloud.ring[i]];
    s.first += std::atan2(p.z(), std::hypot(p.x(), p.y()));
    ++s.second;
  }
  std::vector<double> elevations;
  for (const auto& [ring, s] : sums) elevations.push_back(s.first / s.second);
  std::sort(elevations.begin(), elevations.end());
  double widest = 0;
  for (std::size_t i = 1; i < elevations.size(); ++i) {
    widest = std::max(widest, elevations[i] - elevations[i - 1]);
  }
  return widest > 0 ? std::clamp(1.5 * widest, 0.005, 0.15) : 0.06;
}

// Neighbouring returns on one surface are close in direction and in relative range whatever
// the distance, so clusters are found in (azimuth, elevation, log range) space.
std::vector<ClusterPoint> angular_space(const Cloud& cloud, const Indices& idx, double angle,
                                        double range_ratio) {
  std::vector<ClusterPoint> out;
  out.reserve(idx.size());
  const double w = angle / range_ratio;
  for (int i : idx) {
    const auto& p = cloud.points[static_cast<std::size_t>(i)];
    const double r = p.norm();
    out.push_back({static_cast<float>(std::atan2(p.y(), p.x())),
                   static_cast<float>(std::asin(std::clamp(p.z() / r, -1.0, 1.0))),
                   static_cast<float>(w * std::log(r))});
  }
  return out;
}

std::vector<Indices> clusters(const Cloud& cloud, const Indices& idx, double angle,
                              double range_ratio, int min_points) {
  std::vector<Indices> out;
  if (static_cast<int>(idx.size()) < min_points) return out;
  out = euclidean_clusters(angular_space(cloud, idx, angle, range_ratio), angle, min_points,
                           static_cast<int>(idx.size()));
  for (auto& c : out) {
    for (int& j : c) j = idx[static_cast<std::size_t>(j)];
  }
  return out;
}

Indices plane_inliers(const Cloud& cloud, const Indices& idx, double threshold, int iterations) {
  std::vector<ClusterPoint> pts;
  pts.reserve(idx.size());
  for (int i : idx) {
    const auto& p = cloud.points[static_cast<std::size_t>(i)];
    pts.push_back(
        {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  }
  Indices out = zeus::calibration::ransac_plane(pts, threshold, iterations);
  for (int& j : out) j = idx[static_cast<std::size_t>(j)];
  return out;
}

Indices minus(const Indices& all, const Indices& removed) {
  std::vector<char> gone(*std::max_element(all.begin(), all.end()) + 1, 0);
  for (int i : removed) {
    if (i < static_cast<int>(gone.size())) gone[static_cast<std::size_t>(i)] = 1;
  }
  Indices out;
  for (int i : all) {
    if (!gone[static_cast<std::size_t>(i)]) out.push_back(i);
  }
  return out;
}

// In-plane basis for 2D measurements of a segment.
void plane_basis(const Eigen::Vector3d& n, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  u = n.unitOrthogonal();
  v = n.cross(u);
}

double diameter_of(const std::vector<cv::Point2f>& hull) {
  double best = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    for (std::size_t j = i + 1; j < hull.size(); ++j) {
      best = std::max(best, static_cast<double>(cv::norm(hull[i] - hull[j])));
    }
  }
  return best;
}

std::vector<Eigen::Vector3d> points_of(const Cloud& cloud, const Indices& idx) {
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(idx.size());
  for (int i : idx) pts.push_back(cloud.points[static_cast<std::size_t>(i)]);
  return pts;
}

// The segment's returns gathered again around its total-least-squares plane from `pool` (the
// returns RANSAC chose from). RANSAC's inliers are cut at a fixed distance from a plane through
// three noisy returns; a fit to that truncated set keeps about half of the hypothesis' tilt
// and offset (a degree with 2 cm range noise and a 3 cm threshold), and that error is common
// to all the segment's returns, so no per-point noise model can account for it. Cutting
// instead at 3 sigma around the fit itself (sigma from the median distance of the returns
// kept, which a truncation barely shrinks) converges in a few rounds to a cut where the
// truncation no longer biases the plane. Only the connected part holding most of the segment
// is kept, so that other surfaces crossing the plane do not join it.
Indices regather(const Cloud& cloud, const Indices& segment, const Indices& pool, double angle,
                 const BoardSearchOptions& options) {
  Indices kept = segment;
  std::vector<char> in_segment(cloud.points.size(), 0);
  for (int i : segment) in_segment[static_cast<std::size_t>(i)] = 1;
  for (int round = 0; round < 10; ++round) {
    Eigen::Vector3d normal, centroid;
    double distance = 0;
    const auto pts = points_of(cloud, kept);
    fit_plane(pts, normal, distance, centroid);
    std::vector<double> off;
    off.reserve(pts.size());
    for (const auto& p : pts) off.push_back(std::abs(normal.dot(p) - distance));
    std::nth_element(off.begin(), off.begin() + static_cast<long>(off.size() / 2), off.end());
    const double sigma = 1.4826 * off[off.size() / 2];
    const double cut = std::max(3.0 * sigma, 0.01);
    Indices near;
    for (int i : pool) {
      if (std::abs(normal.dot(cloud.points[static_cast<std::size_t>(i)]) - distance) <= cut) {
        near.push_back(i);
      }
    }
    Indices best;
    std::size_t best_shared = 0;
    for (auto& part :
         clusters(cloud, near, angle, options.neighbour_range_ratio, options.min_points)) {
      std::size_t shared = 0;
      for (int i : part)
        shared += static_cast<std::size_t>(in_segment[static_cast<std::size_t>(i)]);
      if (shared > best_shared) {
        best_shared = shared;
        best = std::move(part);
      }
    }
    if (best.empty()) return kept;
    std::sort(best.begin(), best.end());
    if (best == kept) break;
    kept = std::move(best);
  }
  return kept;
}

// Each ring's returns sorted by azimuth: a board's scan line can be followed past its end into
// what the next beams saw. Rings are also ordered by their mean elevation (ring numbers need
// not follow it: an HDL-64E's lasers are interleaved), so that the scan line above or below a
// board's outermost one can be found.
struct ScanLines {
  std::map<int, std::vector<std::pair<double, int>>> rings;  // azimuth, index into the cloud
  std::map<int, double> elevation;                           // mean elevation of each ring
  std::vector<int> by_elevation;                             // rings, lowest first
  explicit ScanLines(const Cloud& cloud) {
    for (std::size_t i = 0; i < cloud.ring.size(); ++i) {
      const auto& p = cloud.points[i];
      rings[cloud.ring[i]].emplace_back(std::atan2(p.y(), p.x()), static_cast<int>(i));
      elevation[cloud.ring[i]] += std::atan2(p.z(), p.head<2>().norm());
    }
    for (auto& [ring, line] : rings) {
      std::sort(line.begin(), line.end());
      elevation[ring] /= static_cast<double>(line.size());
      by_elevation.push_back(ring);
    }
    std::sort(by_elevation.begin(), by_elevation.end(),
              [&](int a, int b) { return elevation.at(a) < elevation.at(b); });
  }
  // The ring next above (step +1) or below (-1) `ring` in elevation; -1 if there is none.
  int neighbour(int ring, int step) const {
    const auto at = std::find(by_elevation.begin(), by_elevation.end(), ring);
    const auto k = (at - by_elevation.begin()) + step;
    if (k < 0 || k >= static_cast<std::ptrdiff_t>(by_elevation.size())) return -1;
    return by_elevation[static_cast<std::size_t>(k)];
  }
  // The return of `ring` nearest in azimuth to `azimuth`.
  int nearest(int ring, double azimuth) const {
    const auto& line = rings.at(ring);
    auto at = std::lower_bound(line.begin(), line.end(), std::make_pair(azimuth, -1));
    if (at == line.end()) at = line.begin();
    const auto before = at == line.begin() ? line.end() - 1 : at - 1;
    return std::abs(std::remainder(at->first - azimuth, 2 * M_PI)) <=
                   std::abs(std::remainder(before->first - azimuth, 2 * M_PI))
               ? at->second
               : before->second;
  }
};

double wrap(double a) {
  return std::remainder(a, 2 * M_PI);
}

// Distance of a return from a plane along its beam, positive behind the plane.
double along_beam(const Eigen::Vector3d& p, const Eigen::Vector3d& normal, double distance) {
  return (normal.dot(p) - distance) / normal.dot(p.normalized());
}

// A segment's returns split into the board proper and the mixed returns at its outline, with
// the outline's estimate per scan line.
//
// A beam whose footprint straddles the board's edge returns a weak echo that reads long: it lies
// behind the board (centimetres to decimetres in real clouds, growing as less of the footprint
// is on the board) until the next beams reach the background. Taken as board returns they pull
// the plane back and carry the scan line's end out past the edge. So, from each end of a scan
// line, returns behind the plane by more than 2 sigma are mixed, and so are the returns beyond
// the end that lie behind it within a neighbour's range jump; the edge lies between the last
// clean return and the first beam past the mixed ones (the interval the edge residual models).
// A line that is mixed almost throughout grazes the board's top or bottom edge and is dropped.
// Without rings the same test peels mixed returns off the hull.
struct Outline {
  Indices clean;
  std::vector<Eigen::Vector3d> edges, beyond;
};

// The board's outline across the scan lines: between the highest line that crosses the board
// and the line above it, which does not, lies the board's top edge (or corner); likewise at the
// bottom. The scan lines' own ends say where the sides are but, on a board whose top and bottom
// run along the scan lines, nothing about its height: only these intervals do, one ring
// spacing long (7 cm at 2 m for a VLP-16). Each is sampled at a few returns along the chord,
// paired with the neighbouring ring's beam at the same azimuth (that ring's own direction, so a
// ring's real elevation is used); the edge residual expects the outline at the interval's
// midpoint with the variance of a uniform position over it. A neighbouring ring with clean
// board returns of its own (a chord too short to be an edge line) leaves the interval
// ambiguous and gives no bound.
void add_ring_bounds(const Cloud& cloud, const ScanLines& lines,
                     const std::map<int, std::vector<std::pair<double, int>>>& by_ring,
                     const std::map<int, std::pair<std::size_t, std::size_t>>& chords,
                     Outline& out) {
  if (chords.empty()) return;
  std::vector<int> crossing;
  for (const auto& [ring, chord] : chords) crossing.push_back(ring);
  std::sort(crossing.begin(), crossing.end(),
            [&](int a, int b) { return lines.elevation.at(a) < lines.elevation.at(b); });
  const auto is_clean = [&](int index) {
    return std::binary_search(out.clean.begin(), out.clean.end(), index);
  };
  for (const auto& [ring, step] :
       {std::pair{crossing.back(), 1}, std::pair{crossing.front(), -1}}) {
    const int next = lines.neighbour(ring, step);
    if (next < 0) continue;
    const auto& line = by_ring.at(ring);
    const auto [lo, hi] = chords.at(ring);
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> bounds;
    bool ambiguous = false;
    for (const double share : {0.25, 0.5, 0.75}) {
      const auto k = lo + static_cast<std::size_t>(share * static_cast<double>(hi - 1 - lo) + 0.5);
      const Eigen::Vector3d& p = cloud.points[static_cast<std::size_t>(line[k].second)];
      const double azimuth = std::atan2(p.y(), p.x());
      const int other = lines.nearest(next, azimuth);
      if (is_clean(other)) ambiguous = true;
      const Eigen::Vector3d& q = cloud.points[static_cast<std::size_t>(other)];
      const Eigen::Vector3d beam =
          Eigen::AngleAxisd(azimuth - std::atan2(q.y(), q.x()), Eigen::Vector3d::UnitZ()) *
          q.normalized();
      bounds.emplace_back(p, beam);
    }
    if (ambiguous) continue;
    for (const auto& [p, beam] : bounds) {
      out.edges.push_back(p);
      out.beyond.push_back(beam);
    }
  }
}

Outline split_mixed(const Cloud& cloud, const ScanLines* lines, const Indices& kept,
                    const BoardSearchOptions& options) {
  Outline out;
  const auto pts = points_of(cloud, kept);
  Eigen::Vector3d normal, centroid;
  double distance = 0;
  fit_plane(pts, normal, distance, centroid);
  std::vector<double> off;
  off.reserve(pts.size());
  for (const auto& p : pts) off.push_back(std::abs(along_beam(p, normal, distance)));
  std::nth_element(off.begin(), off.begin() + static_cast<long>(off.size() / 2), off.end());
  const double behind = std::max(2.0 * 1.4826 * off[off.size() / 2], 1e-4);
  auto mixed = [&](int i) {
    return along_beam(cloud.points[static_cast<std::size_t>(i)], normal, distance) > behind;
  };
  if (!lines) {
    std::vector<char> gone(kept.size(), 0);
    Eigen::Vector3d u, v;
    plane_basis(normal, u, v);
    for (int round = 0; round < 5; ++round) {
      std::vector<cv::Point2f> flat;
      std::vector<std::size_t> which;
      for (std::size_t j = 0; j < kept.size(); ++j) {
        if (gone[j]) continue;
        const Eigen::Vector3d q = pts[j] - centroid;
        flat.emplace_back(static_cast<float>(q.dot(u)), static_cast<float>(q.dot(v)));
        which.push_back(j);
      }
      std::vector<int> hull;
      cv::convexHull(flat, hull, false, false);
      bool peeled = false;
      for (int h : hull) {
        const std::size_t j = which[static_cast<std::size_t>(h)];
        if (mixed(kept[j])) gone[j] = peeled = true;
      }
      if (!peeled) break;
    }
    for (std::size_t j = 0; j < kept.size(); ++j) {
      if (!gone[j]) out.clean.push_back(kept[j]);
    }
    return out;
  }
  const double centre_azimuth = std::atan2(centroid.y(), centroid.x());
  std::map<int, std::vector<std::pair<double, int>>> by_ring;
  std::map<int, std::pair<std::size_t, std::size_t>> chords;  // clean part of each edge line
  for (int i : kept) {
    const auto& p = cloud.points[static_cast<std::size_t>(i)];
    by_ring[cloud.ring[static_cast<std::size_t>(i)]].emplace_back(
        wrap(std::atan2(p.y(), p.x()) - centre_azimuth), i);
  }
  for (auto& [ring, line] : by_ring) {
    std::sort(line.begin(), line.end());
    const std::size_t n = line.size();
    std::size_t lo = 0, hi = n;
    while (lo < hi && mixed(line[lo].second)) ++lo;
    while (hi > lo && mixed(line[hi - 1].second)) --hi;
    if (hi - lo < std::max<std::size_t>(3, n / 2)) {
      if (hi - lo >= n / 2) {
        for (std::size_t k = lo; k < hi; ++k) out.clean.push_back(line[k].second);
      }
      continue;
    }
    for (std::size_t k = lo; k < hi; ++k) out.clean.push_back(line[k].second);
    std::vector<double> steps;
    for (std::size_t k = lo + 1; k < hi; ++k) steps.push_back(line[k].first - line[k - 1].first);
    std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2),
                     steps.end());
    const double step = steps[steps.size() / 2];
    // Past the line's outermost return, the next beams of the same ring while they are mixed.
    const auto& ring_line = lines->rings.at(ring);
    auto far_end = [&](int outermost, int direction) {
      const auto& p0 = cloud.points[static_cast<std::size_t>(outermost)];
      double azimuth = std::atan2(p0.y(), p0.x());
      auto at =
          std::lower_bound(ring_line.begin(), ring_line.end(), std::make_pair(azimuth, outermost));
      auto k = static_cast<std::ptrdiff_t>(at - ring_line.begin());
      const auto size = static_cast<std::ptrdiff_t>(ring_line.size());
      for (std::ptrdiff_t walked = 1; walked < size; ++walked) {
        const auto& [next_azimuth, next] =
            ring_line[static_cast<std::size_t>(((k + direction * walked) % size + size) % size)];
        if (std::abs(wrap(next_azimuth - azimuth)) > 1.5 * step) break;
        const Eigen::Vector3d& p = cloud.points[static_cast<std::size_t>(next)];
        const double a = along_beam(p, normal, distance);
        if (a <= behind || a > options.neighbour_range_ratio * p.norm()) break;
        azimuth = next_azimuth;
      }
      return Eigen::Vector3d(
          Eigen::AngleAxisd(azimuth + direction * step - std::atan2(p0.y(), p0.x()),
                            Eigen::Vector3d::UnitZ()) *
          p0.normalized());
    };
    out.edges.push_back(cloud.points[static_cast<std::size_t>(line[lo].second)]);
    out.beyond.push_back(far_end(line.front().second, -1));
    out.edges.push_back(cloud.points[static_cast<std::size_t>(line[hi - 1].second)]);
    out.beyond.push_back(far_end(line.back().second, 1));
    chords[ring] = {lo, hi};
  }
  std::sort(out.clean.begin(), out.clean.end());
  add_ring_bounds(cloud, *lines, by_ring, chords, out);
  return out;
}

// Fits, measures and judges one planar segment; empty `how` with the reason in `why` if it is
// not board-like.
LidarBoard judge(const Cloud& cloud, const ScanLines* lines, const Indices& segment,
                 const Indices& pool, double angle, const BoardSpec& board,
                 const BoardSearchOptions& options, double min_coverage, std::string& why,
                 Indices* taken = nullptr) {
  LidarBoard b;
  Indices kept = segment;
  std::sort(kept.begin(), kept.end());
  kept = regather(cloud, kept, pool, angle, options);
  if (taken) *taken = kept;
  if (static_cast<int>(kept.size()) < options.min_points) {
    why = fmt::format("{} points after the plane fit", kept.size());
    return {};
  }
  Outline outline = split_mixed(cloud, lines, kept, options);
  const std::vector<Eigen::Vector3d> pts = points_of(cloud, outline.clean);
  if (static_cast<int>(pts.size()) < options.min_points) {
    why = fmt::format("{} points after the plane fit", pts.size());
    return {};
  }
  b.rms_m = fit_plane(pts, b.normal, b.distance, b.centroid);
  Eigen::Vector3d u, v;
  plane_basis(b.normal, u, v);
  std::vector<cv::Point2f> flat;
  for (const auto& p : pts) {
    const Eigen::Vector3d q = p - b.centroid;
    flat.emplace_back(static_cast<float>(q.dot(u)), static_cast<float>(q.dot(v)));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(flat, hull);
  const double area = cv::contourArea(hull);
  const double diameter = diameter_of(hull);
  b.coverage = area / board.area();
  const double max_diameter =
      board.diagonal() * (1.0 + options.size_tolerance) + 2.0 * options.plane_threshold_m;
  if (b.rms_m > options.max_rms_m) {
    why = fmt::format("not flat ({:.0f} mm RMS)", b.rms_m * 1e3);
    return {};
  }
  if (diameter > max_diameter) {
    why = fmt::format("larger than the board ({:.2f} m across, board diagonal {:.2f} m)", diameter,
                      board.diagonal());
    return {};
  }
  const cv::RotatedRect box = cv::minAreaRect(flat);
  if (box.size.area() > board.area() * (1.0 + options.size_tolerance) * 1.3) {
    why = fmt::format("wider than the board ({:.2f}x{:.2f} m)", box.size.width, box.size.height);
    return {};
  }
  if (b.coverage < min_coverage) {
    why = fmt::format("too small ({:.0f}% of the board's area)", b.coverage * 100);
    return {};
  }
  b.points = pts;
  if (!cloud.intensity.empty()) {
    for (int i : outline.clean) b.intensity.push_back(cloud.intensity[static_cast<std::size_t>(i)]);
  }
  if (lines) {
    b.edges = std::move(outline.edges);
    b.edge_beyond = std::move(outline.beyond);
  } else {
    // The outermost returns are picked where their beams cross the plane: range noise moves a
    // slanted return along the plane, and a hull of noisy positions would pick the returns
    // pushed furthest out by it, not the outermost beams.
    // A beam within a few degrees of the plane (no board return comes from there) has no
    // usable crossing and keeps its position.
    std::vector<cv::Point2f> crossings;
    for (const auto& p : pts) {
      const Eigen::Vector3d dir = p.normalized();
      const double cosine = b.normal.dot(dir);
      const Eigen::Vector3d q =
          (std::abs(cosine) > 0.05 ? Eigen::Vector3d(dir * (b.distance / cosine)) : p) -
          b.centroid;
      crossings.emplace_back(static_cast<float>(q.dot(u)), static_cast<float>(q.dot(v)));
    }
    std::vector<int> outermost;
    cv::convexHull(crossings, outermost, false, false);
    for (int h : outermost) b.edges.push_back(pts[static_cast<std::size_t>(h)]);
  }
  b.score = std::min(b.coverage, 1.0) - 2.0 * std::max(0.0, b.coverage - 1.0) -
            0.2 * b.rms_m / options.max_rms_m;
  return b;
}

}  // namespace

double fit_plane(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d& normal,
                 double& distance, Eigen::Vector3d& centroid) {
  centroid.setZero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(std::max<std::size_t>(points.size(), 1));
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) scatter += (p - centroid) * (p - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  normal = eig.eigenvectors().col(0);
  if (normal.dot(centroid) < 0) normal = -normal;
  distance = normal.dot(centroid);
  return std::sqrt(std::max(0.0, eig.eigenvalues()(0)) /
                   static_cast<double>(std::max<std::size_t>(points.size(), 1)));
}

BoardSearch find_board_candidates(const Cloud& cloud, const BoardSpec& board,
                                  const BoardSearchOptions& options) {
  BoardSearch search;
  // RANSAC's degenerate-sample notes are expected on sparse clusters; reasons are reported here.
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  if (cloud.points.size() < static_cast<std::size_t>(options.min_points)) return search;
  const double angle = neighbour_angle(cloud, options);
  const std::optional<ScanLines> lines =
      cloud.has_ring() ? std::optional<ScanLines>(ScanLines(cloud)) : std::nullopt;
  Indices remaining(cloud.points.size());
  for (std::size_t i = 0; i < remaining.size(); ++i) remaining[i] = static_cast<int>(i);

  // Peel off the big surfaces (floor, walls, ceiling) so that a board on a stand is not joined
  // to them through the stand. RANSAC finds them quickly because they hold most of the points.
  const double large = 2.0 * board.diagonal();
  for (int peel = 0; peel < 8 && static_cast<int>(remaining.size()) > options.min_points; ++peel) {
    const Indices plane = plane_inliers(cloud, remaining, options.plane_threshold_m, 200);
    if (static_cast<int>(plane.size()) < 10 * options.min_points) break;
    Indices removed;
    for (const auto& c :
         clusters(cloud, plane, angle, options.neighbour_range_ratio, options.min_points)) {
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
      for (int i : c) {
        lo = lo.cwiseMin(cloud.points[static_cast<std::size_t>(i)]);
        hi = hi.cwiseMax(cloud.points[static_cast<std::size_t>(i)]);
      }
      if ((hi - lo).norm() > large) removed.insert(removed.end(), c.begin(), c.end());
    }
    if (removed.empty()) break;
    remaining = minus(remaining, removed);
  }

  for (const auto& object :
       clusters(cloud, remaining, angle, options.neighbour_range_ratio, options.min_points)) {
    Indices left = object;
    for (int plane_no = 0; plane_no < 3 && static_cast<int>(left.size()) >= options.min_points;
         ++plane_no) {
      const Indices plane = plane_inliers(cloud, left, options.plane_threshold_m, 100);
      if (static_cast<int>(plane.size()) < options.min_points) break;
      // Returns a segment takes beyond RANSAC's inliers are not offered to the next plane.
      Indices used = plane;
      for (const auto& part :
           clusters(cloud, plane, angle, options.neighbour_range_ratio, options.min_points)) {
        ++search.segments;
        std::string why;
        Indices taken;
        LidarBoard b = judge(cloud, lines ? &*lines : nullptr, part, left, angle, board, options,
                             options.min_coverage, why, &taken);
        used.insert(used.end(), taken.begin(), taken.end());
        if (b.points.empty()) {
          const auto& c = cloud.points[static_cast<std::size_t>(part.front())];
          search.rejected.push_back(
              fmt::format("segment of {} points near ({:.1f}, {:.1f}, "
                          "{:.1f}) m: {}",
                          part.size(), c.x(), c.y(), c.z(), why));
          Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
          for (int i : part) centroid += cloud.points[static_cast<std::size_t>(i)];
          search.rejected_segments.push_back(
              {centroid / static_cast<double>(part.size()), part.size(), why});
          continue;
        }
        b.how = "segmented";
        search.candidates.push_back(std::move(b));
      }
      left = minus(left, used);
    }
  }
  std::sort(search.candidates.begin(), search.candidates.end(),
            [](const LidarBoard& a, const LidarBoard& b) { return a.score > b.score; });
  if (static_cast<int>(search.candidates.size()) > options.max_candidates) {
    search.candidates.resize(static_cast<std::size_t>(options.max_candidates));
  }
  return search;
}

LidarBoard find_board_near(const Cloud& cloud, const BoardSpec& board,
                           const std::array<Eigen::Vector3d, 4>& outline,
                           const BoardSearchOptions& options, std::string& why) {
  const Eigen::Vector3d centre = (outline[0] + outline[1] + outline[2] + outline[3]) / 4.0;
  Eigen::Vector3d n = (outline[1] - outline[0]).cross(outline[3] - outline[0]).normalized();
  if (n.dot(centre) < 0) n = -n;
  const Eigen::Vector3d ex = (outline[1] - outline[0]).normalized();
  const Eigen::Vector3d ey = n.cross(ex);
  const double hx = (outline[1] - outline[0]).norm() / 2.0;
  const double hy = (outline[3] - outline[0]).norm() / 2.0;
  // The extrinsic guess is only approximately right: search a margin around the prediction.
  const double margin = std::max(0.15, 0.05 * centre.norm());
  Indices near;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const Eigen::Vector3d q = cloud.points[i] - centre;
    if (std::abs(q.dot(n)) <= margin && std::abs(q.dot(ex)) <= hx + margin &&
        std::abs(q.dot(ey)) <= hy + margin) {
      near.push_back(static_cast<int>(i));
    }
  }
  if (static_cast<int>(near.size()) < options.min_points) {
    why = fmt::format("only {} returns where the camera sees the board", near.size());
    return {};
  }
  const Indices plane = plane_inliers(cloud, near, options.plane_threshold_m, 200);
  const double angle = neighbour_angle(cloud, options);
  auto parts = clusters(cloud, plane, angle, options.neighbour_range_ratio, options.min_points);
  if (parts.empty()) {
    why = "no planar patch where the camera sees the board";
    return {};
  }
  std::sort(parts.begin(), parts.end(),
            [](const Indices& a, const Indices& b) { return a.size() > b.size(); });
  const std::optional<ScanLines> lines =
      cloud.has_ring() ? std::optional<ScanLines>(ScanLines(cloud)) : std::nullopt;
  LidarBoard b = judge(cloud, lines ? &*lines : nullptr, parts.front(), near, angle, board, options,
                       options.min_coverage / 2, why);
  if (b.points.empty()) return b;
  if (std::acos(std::clamp(std::abs(b.normal.dot(n)), 0.0, 1.0)) > 0.2) {
    why = fmt::format("the patch where the camera sees the board is tilted {:.0f} deg from it",
                      std::acos(std::clamp(std::abs(b.normal.dot(n)), 0.0, 1.0)) * 57.3);
    return {};
  }
  b.how = "guided";
  return b;
}

}  // namespace zeus::calibration
