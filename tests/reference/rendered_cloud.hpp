// One LIDAR revolution of a scene as the car would receive it: the world simulator's renderer
// writes the Velodyne packets, hal/lidar's scanner decodes them into a revolution, in the
// sensor frame (mounted level at `height` above the ground).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "zeus/lidar/scanner.hpp"
#include "zeus/sim_world/lidar_renderer.hpp"

namespace zeus::reference::testing {

// The first whole revolution of `scene` rendered and decoded, the car standing at `car`.
inline std::optional<lidar::PointCloud> first_revolution(const sim_world::Scene& scene,
                                                         const sim_world::LidarRig& rig,
                                                         const sim_world::Pose& car,
                                                         std::int64_t start_ns) {
  const sim_world::LidarRenderer renderer(rig, start_ns);
  const sim_world::GridCaster caster(scene);
  const sim_world::PoseAtTime still = [&](std::int64_t) { return car; };
  std::optional<lidar::PointCloud> first;
  lidar::ScannerConfig config;
  config.model = rig.model;
  config.calibration = rig.calibration;
  lidar::LidarScanner scanner(config, [&](lidar::PointCloud&& cloud) {
    if (!first) first = std::move(cloud);
  });
  const double period_ns = 1e9 / renderer.packets_per_second();
  const int packets = static_cast<int>(2.2 * renderer.packets_per_second() * 60 / rig.rpm);
  std::array<std::uint8_t, lidar::kDataPacketBytes> packet{};
  for (int i = 0; i < packets && !first; ++i) {
    const auto t = start_ns + static_cast<std::int64_t>(i * period_ns);
    renderer.data_packet(t, caster, still, packet);
    scanner.on_data_packet(packet, t);
  }
  return first;
}

inline std::vector<Eigen::Vector3f> render_revolution(const sim_world::Scene& scene,
                                                      sim_world::LidarRig rig, double height,
                                                      std::int64_t start_ns = 0) {
  rig.vehicle_from_lidar = sim_world::Pose::from_xyz_rpy({0, 0, height}, 0, 0, 0);
  const auto first = first_revolution(scene, rig, sim_world::Pose{}, start_ns);
  std::vector<Eigen::Vector3f> out;
  if (!first) return out;
  out.reserve(first->points.size());
  for (const lidar::LidarPoint& p : first->points) out.emplace_back(p.x, p.y, p.z);
  return out;
}

// One revolution of `scene` from a car standing still at `car` (the rear axle's world pose),
// the LIDAR where the rig mounts it, moved into the vehicle frame as zeus-autonomy does.
inline std::vector<Eigen::Vector3f> render_from_car(const sim_world::Scene& scene,
                                                    const sim_world::LidarRig& rig,
                                                    const sim_world::Pose& car) {
  const auto first = first_revolution(scene, rig, car, 0);
  std::vector<Eigen::Vector3f> out;
  if (!first) return out;
  out.reserve(first->points.size());
  for (const lidar::LidarPoint& p : first->points) {
    const auto v = rig.vehicle_from_lidar.apply({p.x, p.y, p.z});
    out.emplace_back(float(v.x), float(v.y), float(v.z));
  }
  return out;
}

// A street: a parked car, two pedestrians and a pole on flat ground.
inline sim_world::Scene street_scene() {
  using namespace sim_world;
  Scene s;
  s.boxes.push_back(
      {Pose::from_xyz_rpy({12, 4, 0.75}, 0, 0, 0.3), {2.25, 0.9, 0.75}, materials::kCarPaint});
  s.cylinders.push_back({{8, -2}, 0.25, 0, 1.75, materials::kClothing});
  s.cylinders.push_back({{15, -7}, 0.25, 0, 1.75, materials::kClothing});
  s.cylinders.push_back({{16, 7}, 0.1, 0, 3.0, materials::kMetal});
  return s;
}

}  // namespace zeus::reference::testing
