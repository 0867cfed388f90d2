#include "zeus/calibration/euclidean_clusters.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace zeus::calibration {
namespace {

bool finite(const ClusterPoint& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

// The squared distance as FLANN's L2_Simple computes it (float, coordinates in order), so that
// a pair at the tolerance is joined or not exactly as PCL's kd-tree decides.
float squared_distance(const ClusterPoint& a, const ClusterPoint& b) {
  float sum = 0.0f;
  for (int k = 0; k < 3; ++k) {
    const float d = a[static_cast<std::size_t>(k)] - b[static_cast<std::size_t>(k)];
    sum += d * d;
  }
  return sum;
}

constexpr int kKeyBits = 21;
constexpr double kMaxCells = static_cast<double>(1 << (kKeyBits - 1));

// The points in cells of at least the tolerance, so all of a point's neighbours lie in the 27
// cells around its own. Each cell keeps its not yet clustered points first, so a search only
// walks points it can still take.
class Grid {
 public:
  Grid(const std::vector<ClusterPoint>& points, double radius) : points_(points) {
    std::array<double, 3> lo{}, hi{};
    lo.fill(std::numeric_limits<double>::max());
    hi.fill(std::numeric_limits<double>::lowest());
    for (const auto& p : points) {
      if (!finite(p)) continue;
      for (std::size_t k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], static_cast<double>(p[k]));
        hi[k] = std::max(hi[k], static_cast<double>(p[k]));
      }
    }
    // A margin over the radius absorbs the float rounding of the distance test; a wide spread
    // makes cells larger (still correct, only slower) so that a key fits in 21 bits.
    cell_ = std::max(radius * 1.001, 1e-30);
    for (std::size_t k = 0; k < 3; ++k) {
      if (hi[k] > lo[k]) cell_ = std::max(cell_, (hi[k] - lo[k]) / kMaxCells);
    }
    lo_ = lo;
    std::vector<std::pair<std::uint64_t, int>> keyed;
    keyed.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (finite(points[i])) keyed.emplace_back(key_of(cell_of(points[i])), static_cast<int>(i));
    }
    std::sort(keyed.begin(), keyed.end());
    order_.resize(keyed.size());
    slot_.assign(points.size(), -1);
    cell_index_.assign(points.size(), -1);
    cells_.reserve(keyed.size() / 4 + 1);
    std::unordered_map<std::uint64_t, int> by_key;
    by_key.reserve(keyed.size() / 2 + 1);
    for (std::size_t s = 0; s < keyed.size(); ++s) {
      if (s == 0 || keyed[s].first != keyed[s - 1].first) {
        by_key.emplace(keyed[s].first, static_cast<int>(cells_.size()));
        cells_.push_back({static_cast<int>(s), static_cast<int>(s), {}});
      }
      auto& c = cells_.back();
      order_[s] = keyed[s].second;
      slot_[static_cast<std::size_t>(keyed[s].second)] = static_cast<int>(s);
      cell_index_[static_cast<std::size_t>(keyed[s].second)] = static_cast<int>(cells_.size() - 1);
      ++c.end;
    }
    for (auto& c : cells_) {
      const auto centre =
          cell_of(points[static_cast<std::size_t>(order_[static_cast<std::size_t>(c.begin)])]);
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dz = -1; dz <= 1; ++dz) {
            const auto found =
                by_key.find(key_of({centre[0] + dx, centre[1] + dy, centre[2] + dz}));
            if (found != by_key.end()) c.neighbours.push_back(found->second);
          }
        }
      }
    }
  }

  // Takes `i` out of its cell's unclustered points.
  void take(int i) {
    auto& c = cells_[static_cast<std::size_t>(cell_index_[static_cast<std::size_t>(i)])];
    const int at = slot_[static_cast<std::size_t>(i)];
    const int last = --c.end;
    const int moved = order_[static_cast<std::size_t>(last)];
    order_[static_cast<std::size_t>(at)] = moved;
    slot_[static_cast<std::size_t>(moved)] = at;
    order_[static_cast<std::size_t>(last)] = i;
    slot_[static_cast<std::size_t>(i)] = last;
  }

  // Takes every unclustered point closer than the radius to `i` and appends it to `queue`.
  void take_neighbours(int i, float radius2, std::vector<int>& queue) {
    const auto& p = points_[static_cast<std::size_t>(i)];
    for (const int n :
         cells_[static_cast<std::size_t>(cell_index_[static_cast<std::size_t>(i)])].neighbours) {
      auto& c = cells_[static_cast<std::size_t>(n)];
      for (int s = c.begin; s < c.end;) {
        const int q = order_[static_cast<std::size_t>(s)];
        if (squared_distance(p, points_[static_cast<std::size_t>(q)]) < radius2) {
          take(q);
          queue.push_back(q);
        } else {
          ++s;
        }
      }
    }
  }

  bool gridded(int i) const { return cell_index_[static_cast<std::size_t>(i)] >= 0; }

 private:
  struct Cell {
    int begin, end;  // [begin, end) of order_: the cell's unclustered points
    std::vector<int> neighbours;
  };

  std::array<std::int64_t, 3> cell_of(const ClusterPoint& p) const {
    std::array<std::int64_t, 3> c{};
    for (std::size_t k = 0; k < 3; ++k) {
      c[k] =
          1 + static_cast<std::int64_t>(std::floor((static_cast<double>(p[k]) - lo_[k]) / cell_));
    }
    return c;
  }
  static std::uint64_t key_of(const std::array<std::int64_t, 3>& c) {
    const std::uint64_t mask = (std::uint64_t{1} << kKeyBits) - 1;
    return ((static_cast<std::uint64_t>(c[0]) & mask) << (2 * kKeyBits)) |
           ((static_cast<std::uint64_t>(c[1]) & mask) << kKeyBits) |
           (static_cast<std::uint64_t>(c[2]) & mask);
  }

  const std::vector<ClusterPoint>& points_;
  double cell_ = 1.0;
  std::array<double, 3> lo_{};
  std::vector<int> order_, slot_, cell_index_;
  std::vector<Cell> cells_;
};

}  // namespace

std::vector<std::vector<int>> euclidean_clusters(const std::vector<ClusterPoint>& points,
                                                 double tolerance, int min_points, int max_points) {
  std::vector<std::vector<int>> out;
  if (points.empty()) return out;
  // PCL hands the tolerance on as a float and compares squared float distances with the float
  // square of that radius, strictly.
  const double radius = static_cast<float>(tolerance);
  const auto radius2 = static_cast<float>(radius * radius);
  Grid grid(points, std::max(radius, 0.0));
  std::vector<char> clustered(points.size(), 0);
  std::vector<int> queue;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (clustered[i]) continue;
    queue.assign(1, static_cast<int>(i));
    if (grid.gridded(static_cast<int>(i))) {
      grid.take(static_cast<int>(i));
      for (std::size_t k = 0; k < queue.size(); ++k) grid.take_neighbours(queue[k], radius2, queue);
    }
    for (const int q : queue) clustered[static_cast<std::size_t>(q)] = 1;
    const auto size = static_cast<long>(queue.size());
    if (size < min_points || size > max_points) continue;
    std::sort(queue.begin(), queue.end());
    out.push_back(queue);
  }
  // PCL's own order: largest first, by the same sort over the clusters in order of discovery.
  std::sort(out.rbegin(), out.rend(), [](const std::vector<int>& a, const std::vector<int>& b) {
    return a.size() < b.size();
  });
  return out;
}

}  // namespace zeus::calibration
