// A camera in the world: the scene's surfaces as polygons, clipped to the view, projected with
// OpenCV's own distortion models (cv::projectPoints for plumb_bob and rational,
// cv::fisheye::projectPoints for fisheye) through the configured intrinsics, painted far to near,
// then exposure gain and per-pixel noise. Camera frame: the optical one (x right, y down,
// z forward).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "zeus/sim_world/scene.hpp"

namespace zeus::sim_world {

// ROS camera_info names: plumb_bob (k1 k2 p1 p2 k3), rational_polynomial (k1 k2 p1 p2 k3 k4 k5
// k6), equidistant/fisheye (k1 k2 k3 k4).
enum class DistortionModel : std::uint8_t { kPlumbBob, kRational, kFisheye };

struct CameraIntrinsics {
  int width = 1280, height = 720;
  double fx = 900, fy = 900, cx = 640, cy = 360;
  DistortionModel model = DistortionModel::kPlumbBob;
  std::vector<double> distortion;  // missing coefficients are 0
};

struct CameraRig {
  CameraIntrinsics intrinsics;
  Pose vehicle_from_camera;  // T_vehicle_camera, camera in the optical frame
  double exposure_gain = 1.0;
  double noise_sigma = 2.0;  // grey levels
  std::uint64_t seed = 1;
};

// The optical frame's axes in a vehicle frame (x forward, y left, z up): a camera looking along
// the car's x axis from `position`.
Pose forward_camera_mount(Vec3 position);

// Pixels of camera-frame points (z > 0) through the intrinsics' model.
std::vector<cv::Point2d> project(const CameraIntrinsics& intrinsics,
                                 const std::vector<Vec3>& camera_points);

class CameraRenderer {
 public:
  explicit CameraRenderer(CameraRig rig);
  // BGR frame of the scene seen with the car at world_from_vehicle; frame_index picks the noise.
  cv::Mat render(const Scene& scene, const Pose& world_from_vehicle,
                 std::uint64_t frame_index) const;
  const CameraRig& rig() const { return rig_; }

 private:
  static constexpr int kNoiseMargin = 64;  // the noise tile's extra columns and rows
  void make_noise_tile();
  void add_noise(cv::Mat& image, std::uint64_t frame_index) const;

  CameraRig rig_;
  cv::Mat noise_tile_;  // CV_16SC3, N(0, noise_sigma) grey levels; empty without noise
  cv::Mat camera_matrix_, coefficients_;
  double x_bound_ = 1, y_bound_ = 1;  // |x/z|, |y/z| kept after clipping (the view plus margin)
};

}  // namespace zeus::sim_world
