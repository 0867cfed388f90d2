// LIDAR perception on one revolution in the vehicle frame (x forward, y left, z up): crop,
// ground plane, Euclidean clusters of the rest.
//
// Ground: the lowest point of each 2 m cell is a candidate; RANSAC (fixed seed and count) finds
// a plane through the candidates, least squares over its inliers refines it, and a Kalman
// filter on (a, b, c) of z = a x + b y + c smooths it from revolution to revolution; points
// within `ground_threshold` of it are ground.
// Clusters: exactly the connected components of "closer than `cluster_tolerance`" (what PCL's
// EuclideanClusterExtraction computes), found on a voxel grid of edge tolerance / sqrt(3): all
// points of one voxel are within the tolerance of each other, so only voxel pairs are tested,
// each pair stopping at its first close point pair. With `cluster_z_scale` below 1 vertical
// distances count less: a spinning LIDAR's beams are 2 degrees apart on a VLP-16, 1 m at 30 m,
// so at range a person is rows of returns far apart above each other, one object all the same.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "zeus/reference/tracking/tracker.hpp"

namespace zeus::reference {

struct CropBox {
  double x_min = -20, x_max = 40;  // the paper's 40 m ahead
  double y_min = -15, y_max = 15;
  double z_min = -3, z_max = 1.5;  // relative to the sensor frame's origin
};

struct PerceptionConfig {
  CropBox crop;
  double ground_cell = 2.0;        // m: one candidate per cell
  double ground_threshold = 0.15;  // m from the plane
  int ransac_iterations = 60;
  double plane_process_noise = 0.02;  // per sqrt(s), on a, b and c
  double plane_measurement_noise = 0.01;
  double cluster_tolerance = 0.5;  // m
  double cluster_z_scale = 1.0;    // vertical distances times this (1: Euclidean, as PCL)
  int min_cluster_points = 5;
  int max_cluster_points = 50000;
};

struct GroundPlane {
  double a = 0, b = 0, c = 0;  // z = a x + b y + c
  double height(double x, double y) const { return a * x + b * y + c; }
};

struct Cluster {
  std::vector<std::uint32_t> indices;  // into the input cloud
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  Eigen::Vector3f min = Eigen::Vector3f::Zero(), max = Eigen::Vector3f::Zero();
};

struct PerceptionResult {
  GroundPlane ground;
  std::vector<std::uint32_t> obstacle_indices;  // cropped, not ground
  std::vector<Cluster> clusters;                // largest first
};

// The stateful part is the ground plane's filter; everything else is per revolution.
class LidarPerception {
 public:
  explicit LidarPerception(PerceptionConfig config);
  PerceptionResult process(const std::vector<Eigen::Vector3f>& cloud, double time);
  const PerceptionConfig& config() const { return config_; }

 private:
  std::optional<GroundPlane> fit_ground(const std::vector<Eigen::Vector3f>& cloud,
                                        const std::vector<std::uint32_t>& cropped) const;

  PerceptionConfig config_;
  Eigen::Vector3d plane_{0, 0, 0};
  Eigen::Matrix3d plane_cov_ = Eigen::Matrix3d::Identity();
  std::optional<double> last_time_;
  // Voxel grid scratch, reused: voxel id per cell (-1 empty), the cells touched.
  std::vector<std::int32_t> grid_;
  std::vector<std::uint32_t> touched_;
};

// Connected components of points closer than `tolerance` among `indices` (the exact
// Euclidean clustering), by the voxel grid above; components outside [min, max] points are
// dropped. Sorted largest first.
std::vector<Cluster> euclidean_clusters(const std::vector<Eigen::Vector3f>& cloud,
                                        const std::vector<std::uint32_t>& indices, double tolerance,
                                        int min_points, int max_points, double z_scale = 1.0);

// How tall a cluster can be, as the LIDAR sampled it: `low` is its top return above the ground;
// the beam above that row passed over it, so it is shorter than `high` (low plus the beams'
// vertical spacing at its range). Near the sensor the two are close; at 30 m on a VLP-16 they
// are a metre apart, and a person and an animal are told apart by their width as well.
struct HeightBounds {
  double low = 0, high = 0;
};
struct ClassifierConfig {
  Eigen::Vector3d sensor = Eigen::Vector3d::Zero();  // the LIDAR's origin in the cloud's frame
  double beam_spacing_rad = 0.0349;                  // neighbouring beams (VLP-16: 2 degrees)
  double person_min_top = 0.9, person_max_top = 2.1, person_max_footprint = 1.0;
  double animal_min_top = 0.3, animal_max_top = 1.6, animal_max_footprint = 2.0;
};
HeightBounds height_bounds(const Cluster& cluster, const GroundPlane& ground,
                           const ClassifierConfig& config);
// Size heuristics by distance: a person (narrow, its top where a person's head can be and the
// next beam above missing it), an animal (or a box of that size), or a thing.
ObjectClass classify_cluster(const Cluster& cluster, const GroundPlane& ground,
                             const ClassifierConfig& config);

// A cluster as the tracker's measurement: the centroid of the visible surface moved away from
// the sensor by the mean depth of a round object of the cluster's width behind its visible
// side (pi/4 of its radius), so it estimates the object's centre, not its front.
Detection cluster_detection(const Cluster& cluster, ObjectClass object_class);

}  // namespace zeus::reference
