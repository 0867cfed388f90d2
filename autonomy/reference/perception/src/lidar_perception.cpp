#include "zeus/reference/perception/lidar_perception.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <unordered_map>

namespace zeus::reference {
namespace {

bool inside(const CropBox& b, const Eigen::Vector3f& p) {
  return p.x() >= b.x_min && p.x() <= b.x_max && p.y() >= b.y_min && p.y() <= b.y_max &&
         p.z() >= b.z_min && p.z() <= b.z_max && std::isfinite(p.x());
}

// Least-squares plane z = a x + b y + c through points (total least squares on the normal).
std::optional<Eigen::Vector3d> fit_plane(const std::vector<Eigen::Vector3d>& pts) {
  if (pts.size() < 3) return std::nullopt;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (std::abs(n.z()) < 0.7) return std::nullopt;  // steeper than ~45 degrees: not ground
  return Eigen::Vector3d(-n.x() / n.z(), -n.y() / n.z(), n.dot(mean) / n.z());
}

}  // namespace

LidarPerception::LidarPerception(PerceptionConfig config) : config_(config) {}

std::optional<GroundPlane> LidarPerception::fit_ground(
    const std::vector<Eigen::Vector3f>& cloud, const std::vector<std::uint32_t>& cropped) const {
  const CropBox& b = config_.crop;
  const int nx = static_cast<int>(std::ceil((b.x_max - b.x_min) / config_.ground_cell));
  const int ny = static_cast<int>(std::ceil((b.y_max - b.y_min) / config_.ground_cell));
  std::vector<std::int64_t> lowest(static_cast<std::size_t>(nx * ny), -1);
  for (std::uint32_t i : cropped) {
    const Eigen::Vector3f& p = cloud[i];
    const int cx = std::min(nx - 1, static_cast<int>((p.x() - b.x_min) / config_.ground_cell));
    const int cy = std::min(ny - 1, static_cast<int>((p.y() - b.y_min) / config_.ground_cell));
    std::int64_t& slot = lowest[static_cast<std::size_t>(cy * nx + cx)];
    if (slot < 0 || p.z() < cloud[static_cast<std::size_t>(slot)].z()) slot = i;
  }
  std::vector<Eigen::Vector3d> candidates;
  for (std::int64_t i : lowest)
    if (i >= 0) candidates.push_back(cloud[static_cast<std::size_t>(i)].cast<double>());
  if (candidates.size() < 3) return std::nullopt;

  std::mt19937 rng(12345);  // fixed: the same cloud gives the same plane
  std::uniform_int_distribution<std::size_t> pick(0, candidates.size() - 1);
  std::vector<Eigen::Vector3d> best_inliers;
  for (int it = 0; it < config_.ransac_iterations; ++it) {
    const Eigen::Vector3d& p0 = candidates[pick(rng)];
    const Eigen::Vector3d& p1 = candidates[pick(rng)];
    const Eigen::Vector3d& p2 = candidates[pick(rng)];
    Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
    if (n.norm() < 1e-6) continue;
    n.normalize();
    if (std::abs(n.z()) < 0.9) continue;  // ground is near level
    std::vector<Eigen::Vector3d> inliers;
    for (const auto& c : candidates)
      if (std::abs(n.dot(c - p0)) < config_.ground_threshold) inliers.push_back(c);
    if (inliers.size() > best_inliers.size()) best_inliers = std::move(inliers);
  }
  const std::optional<Eigen::Vector3d> abc = fit_plane(best_inliers);
  if (!abc) return std::nullopt;
  return GroundPlane{(*abc)[0], (*abc)[1], (*abc)[2]};
}

PerceptionResult LidarPerception::process(const std::vector<Eigen::Vector3f>& cloud, double time) {
  PerceptionResult out;
  std::vector<std::uint32_t> cropped;
  cropped.reserve(cloud.size() / 2);
  for (std::uint32_t i = 0; i < cloud.size(); ++i)
    if (inside(config_.crop, cloud[i])) cropped.push_back(i);

  // Kalman filter on the plane: random walk, measured directly by the fit.
  const std::optional<GroundPlane> fit = fit_ground(cloud, cropped);
  if (fit) {
    const Eigen::Vector3d z(fit->a, fit->b, fit->c);
    if (!last_time_) {
      plane_ = z;
      plane_cov_ = Eigen::Matrix3d::Identity() * std::pow(config_.plane_measurement_noise, 2);
    } else {
      const double dt = std::max(0.0, time - *last_time_);
      plane_cov_ += Eigen::Matrix3d::Identity() * std::pow(config_.plane_process_noise, 2) * dt;
      const Eigen::Matrix3d r =
          Eigen::Matrix3d::Identity() * std::pow(config_.plane_measurement_noise, 2);
      const Eigen::Matrix3d k = plane_cov_ * (plane_cov_ + r).inverse();
      plane_ += k * (z - plane_);
      plane_cov_ = (Eigen::Matrix3d::Identity() - k) * plane_cov_;
    }
    last_time_ = time;
  }
  out.ground = {plane_[0], plane_[1], plane_[2]};
  const double norm = std::sqrt(1 + plane_[0] * plane_[0] + plane_[1] * plane_[1]);
  for (std::uint32_t i : cropped) {
    const Eigen::Vector3f& p = cloud[i];
    const double dist = (p.z() - out.ground.height(p.x(), p.y())) / norm;
    if (dist > config_.ground_threshold) out.obstacle_indices.push_back(i);
  }
  out.clusters = euclidean_clusters(cloud, out.obstacle_indices, config_.cluster_tolerance,
                                    config_.min_cluster_points, config_.max_cluster_points,
                                    config_.cluster_z_scale);
  return out;
}

std::vector<Cluster> euclidean_clusters(const std::vector<Eigen::Vector3f>& cloud,
                                        const std::vector<std::uint32_t>& indices, double tolerance,
                                        int min_points, int max_points, double z_scale) {
  std::vector<Cluster> clusters;
  if (indices.empty()) return clusters;
  const float voxel = static_cast<float>(tolerance / std::sqrt(3.0)) * 0.999f;
  const float tol2 = static_cast<float>(tolerance * tolerance);
  const Eigen::Vector3f scale(1.0f, 1.0f, static_cast<float>(z_scale));

  // Voxel of every point; voxels are numbered in order of first appearance.
  struct Key {
    std::int32_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      return (static_cast<std::size_t>(static_cast<std::uint32_t>(k.x)) * 73856093u) ^
             (static_cast<std::size_t>(static_cast<std::uint32_t>(k.y)) * 19349663u) ^
             (static_cast<std::size_t>(static_cast<std::uint32_t>(k.z)) * 83492791u);
    }
  };
  std::unordered_map<Key, std::uint32_t, KeyHash> voxel_of;
  voxel_of.reserve(indices.size());
  std::vector<Key> keys;
  std::vector<std::uint32_t> point_voxel(indices.size());
  for (std::size_t i = 0; i < indices.size(); ++i) {
    const Eigen::Vector3f p = cloud[indices[i]].cwiseProduct(scale);
    const Key k{static_cast<std::int32_t>(std::floor(p.x() / voxel)),
                static_cast<std::int32_t>(std::floor(p.y() / voxel)),
                static_cast<std::int32_t>(std::floor(p.z() / voxel))};
    const auto [it, added] = voxel_of.try_emplace(k, static_cast<std::uint32_t>(keys.size()));
    if (added) keys.push_back(k);
    point_voxel[i] = it->second;
  }
  // Points grouped by voxel (counting sort).
  const std::size_t nv = keys.size();
  std::vector<std::uint32_t> start(nv + 1, 0), members(indices.size());
  for (std::uint32_t v : point_voxel) ++start[v + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < indices.size(); ++i) members[fill[point_voxel[i]]++] = indices[i];
  }

  std::vector<std::uint32_t> parent(nv);
  for (std::uint32_t v = 0; v < nv; ++v) parent[v] = v;
  auto find = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  // Voxels up to two apart per axis can hold points within the tolerance; each unordered
  // pair once (the lexicographically positive half of the offsets).
  for (std::uint32_t a = 0; a < nv; ++a) {
    for (int dx = -2; dx <= 2; ++dx)
      for (int dy = -2; dy <= 2; ++dy)
        for (int dz = -2; dz <= 2; ++dz) {
          if (dx < 0 || (dx == 0 && (dy < 0 || (dy == 0 && dz <= 0)))) continue;
          const Key k{keys[a].x + dx, keys[a].y + dy, keys[a].z + dz};
          const auto it = voxel_of.find(k);
          if (it == voxel_of.end()) continue;
          const std::uint32_t b = it->second;
          const std::uint32_t ra = find(a), rb = find(b);
          if (ra == rb) continue;
          bool close = false;
          for (std::uint32_t i = start[a]; i < start[a + 1] && !close; ++i)
            for (std::uint32_t j = start[b]; j < start[b + 1]; ++j)
              if ((cloud[members[i]] - cloud[members[j]]).cwiseProduct(scale).squaredNorm() <=
                  tol2) {
                close = true;
                break;
              }
          if (close) parent[ra] = rb;
        }
  }

  std::unordered_map<std::uint32_t, std::size_t> cluster_of;
  for (std::uint32_t v = 0; v < nv; ++v) {
    const std::uint32_t r = find(v);
    const auto [it, added] = cluster_of.try_emplace(r, clusters.size());
    if (added) clusters.emplace_back();
    Cluster& c = clusters[it->second];
    c.indices.insert(c.indices.end(), members.begin() + start[v], members.begin() + start[v + 1]);
  }
  std::erase_if(clusters, [&](const Cluster& c) {
    return static_cast<int>(c.indices.size()) < min_points ||
           static_cast<int>(c.indices.size()) > max_points;
  });
  for (Cluster& c : clusters) {
    std::sort(c.indices.begin(), c.indices.end());
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    c.min = c.max = cloud[c.indices.front()];
    for (std::uint32_t i : c.indices) {
      sum += cloud[i];
      c.min = c.min.cwiseMin(cloud[i]);
      c.max = c.max.cwiseMax(cloud[i]);
    }
    c.centroid = sum / static_cast<float>(c.indices.size());
  }
  std::sort(clusters.begin(), clusters.end(), [](const Cluster& a, const Cluster& b) {
    return a.indices.size() != b.indices.size() ? a.indices.size() > b.indices.size()
                                                : a.indices.front() < b.indices.front();
  });
  return clusters;
}

HeightBounds height_bounds(const Cluster& c, const GroundPlane& ground,
                           const ClassifierConfig& config) {
  const Eigen::Vector3d centroid = c.centroid.cast<double>();
  const double range = (centroid.head<2>() - config.sensor.head<2>()).norm();
  const double low = c.max.z() - ground.height(centroid.x(), centroid.y());
  return {low, low + range * std::tan(config.beam_spacing_rad)};
}

ObjectClass classify_cluster(const Cluster& c, const GroundPlane& ground,
                             const ClassifierConfig& config) {
  const Eigen::Vector3f extent = c.max - c.min;
  const double footprint = std::max(extent.x(), extent.y());
  const HeightBounds h = height_bounds(c, ground, config);
  if (footprint < config.person_max_footprint && h.low >= config.person_min_top &&
      h.low < config.person_max_top)
    return ObjectClass::kPedestrian;
  if (footprint < config.animal_max_footprint && h.low >= config.animal_min_top &&
      h.low < config.animal_max_top)
    return ObjectClass::kAnimal;
  return ObjectClass::kUnknown;
}

Detection cluster_detection(const Cluster& c, ObjectClass object_class) {
  Detection d;
  d.object_class = object_class;
  const Eigen::Vector3d centroid = c.centroid.cast<double>();
  const Eigen::Vector3d extent = (c.max - c.min).cast<double>();
  Eigen::Vector2d ray = centroid.head<2>();
  const double range = ray.norm();
  if (range > 1e-6) ray /= range;
  // Width across the line of sight: the extent projected on the ray's normal.
  const double width = std::abs(extent.x() * ray.y()) + std::abs(extent.y() * ray.x());
  d.position = centroid;
  d.position.head<2>() += ray * (std::numbers::pi / 4) * (width / 2);
  d.size = {std::max(extent.x(), extent.y()), std::min(extent.x(), extent.y()), extent.z()};
  d.confidence = 1;
  return d;
}

}  // namespace zeus::reference
