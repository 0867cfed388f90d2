// Renders whole revolutions through LidarRenderer and decodes them with the driver's decoder.
#pragma once

#include <cstdint>
#include <vector>

#include "zeus/lidar/decoder.hpp"
#include "zeus/sim_world/lidar_renderer.hpp"

namespace zeus::sim_world::test {

// A decoded point with its firing time (s after the sweep's start) and its world position
// under the pose at that time.
struct WorldPoint {
  lidar::LidarPoint sensor;
  double t_s = 0;
  Vec3 world;
};

inline std::vector<WorldPoint> sweep(const LidarRenderer& renderer, const RayCaster& caster,
                                     const PoseAtTime& pose, std::int64_t start_ns,
                                     double duration_s = 0.1) {
  const lidar::VelodyneDecoder& decoder = renderer.geometry();
  const double period_ns = 1e9 / renderer.packets_per_second();
  const int packets = static_cast<int>(duration_s * renderer.packets_per_second());
  std::vector<WorldPoint> out;
  std::vector<lidar::LidarPoint> points;
  std::array<std::uint8_t, lidar::kDataPacketBytes> bytes{};
  for (int i = 0; i < packets; ++i) {
    const auto utc = start_ns + static_cast<std::int64_t>(i * period_ns);
    renderer.data_packet(utc, caster, pose, bytes);
    lidar::DataPacket packet;
    if (lidar::decode_data_packet(bytes, packet)) continue;
    points.clear();
    decoder.decode(packet, static_cast<float>(static_cast<double>(utc - start_ns) * 1e-9), points);
    for (const lidar::LidarPoint& p : points) {
      const auto t_ns = start_ns + static_cast<std::int64_t>(std::llround(p.time_s * 1e9));
      const Pose world_from_lidar = pose(t_ns) * renderer.rig().vehicle_from_lidar;
      out.push_back({p, p.time_s, world_from_lidar.apply({p.x, p.y, p.z})});
    }
  }
  return out;
}

}  // namespace zeus::sim_world::test
