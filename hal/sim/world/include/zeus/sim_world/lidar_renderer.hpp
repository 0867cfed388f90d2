// A Velodyne in the world: each firing's beam (the hal/lidar decoder's own geometry, inverted)
// is placed by the vehicle's pose at that firing's time and the sensor's mounting, cast into
// the scene, and written with range noise, dropouts and the material's intensity into a data
// packet through hal/lidar's encoder. Noise is a pure function of (seed, packet time, return),
// so a packet's bytes depend only on its inputs.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>

#include "zeus/lidar/calibration.hpp"
#include "zeus/lidar/packet.hpp"
#include "zeus/sim_lidar/velodyne_simulator.hpp"
#include "zeus/sim_world/scene.hpp"

namespace zeus::sim_world {

struct LidarNoise {
  double range_sigma_m = 0.02;
  double dropout_probability = 0.001;  // a return lost (no echo) regardless of target
};

struct LidarRig {
  lidar::Model model = lidar::Model::kVlp16;
  lidar::Calibration calibration;  // e.g. builtin_calibration(model) or load_calibration(file)
  double rpm = 600;
  Pose vehicle_from_lidar;  // T_vehicle_lidar: the sensor's pose on the car
  LidarNoise noise;
  std::uint64_t seed = 1;
};

// T_world_vehicle at a time (ns on the same clock as the packets').
using PoseAtTime = std::function<Pose(std::int64_t utc_ns)>;

class LidarRenderer {
 public:
  // Throws lidar::CalibrationError when the calibration does not fit the model.
  explicit LidarRenderer(LidarRig rig, std::int64_t start_utc_ns = 0);

  double packets_per_second() const { return spin_.packets_per_second(); }
  // The data packet whose first firing is at utc_ns.
  void data_packet(std::int64_t utc_ns, const RayCaster& world, const PoseAtTime& pose,
                   std::span<std::uint8_t, lidar::kDataPacketBytes> out) const;
  void position_packet(std::int64_t utc_ns, double lat_deg, double lon_deg,
                       std::span<std::uint8_t, lidar::kPositionPacketBytes> out) const {
    spin_.position_packet(utc_ns, lat_deg, lon_deg, out);
  }
  const lidar::VelodyneDecoder& geometry() const { return spin_.geometry(); }
  const LidarRig& rig() const { return rig_; }
  // Rays cast so far (the benchmark's count; each return casts one or two).
  std::uint64_t rays_cast() const { return rays_cast_; }

 private:
  std::uint16_t raw_range(int laser, std::uint16_t azimuth, const Pose& world_from_lidar,
                          const RayCaster& world, std::uint64_t noise_key,
                          std::uint8_t& intensity) const;

  LidarRig rig_;
  sim_lidar::VelodyneSimulator spin_;  // packet framing and the decoder geometry
  bool two_point_ = false;
  double max_range_m_ = 0;
  mutable std::uint64_t rays_cast_ = 0;
};

}  // namespace zeus::sim_world
