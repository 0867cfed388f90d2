#include "zeus/sim_world/lidar_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "splitmix.hpp"

namespace zeus::sim_world {
namespace {

double unit_uniform(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}
// One standard normal from a key (Box-Muller on two derived uniforms).
double standard_normal(std::uint64_t key) {
  const double u1 = std::max(unit_uniform(splitmix(key)), 1e-300);
  const double u2 = unit_uniform(splitmix(key ^ 0xA5A5A5A5A5A5A5A5ull));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

Vec3 to_vec(const lidar::Point3& p) {
  return {p.x, p.y, p.z};
}

sim_lidar::SimulatorConfig spin_config(const LidarRig& rig, std::int64_t start_utc_ns) {
  sim_lidar::SimulatorConfig config;
  config.model = rig.model;
  config.calibration = rig.calibration;
  config.rpm = rig.rpm;
  config.start_utc_ns = start_utc_ns;
  config.scene = {};
  return config;
}

}  // namespace

LidarRenderer::LidarRenderer(LidarRig rig, std::int64_t start_utc_ns)
    : rig_(std::move(rig)), spin_(spin_config(rig_, start_utc_ns)) {
  two_point_ =
      std::any_of(rig_.calibration.lasers.begin(), rig_.calibration.lasers.end(),
                  [](const lidar::LaserCorrection& c) { return c.two_pt_correction_available; });
}

std::uint16_t LidarRenderer::raw_range(int laser, std::uint16_t azimuth,
                                       const Pose& world_from_lidar, const RayCaster& world,
                                       std::uint64_t noise_key, std::uint8_t& intensity) const {
  // The decoder maps a raw distance to a point linearly, except for the HDL-64E's two-point
  // correction (linear in |x|, |y|): cast along the chord of a long span, then, with two-point
  // corrections, again along the local chord around the first hit.
  const lidar::VelodyneDecoder& g = spin_.geometry();
  const double max_range = lidar::timing(rig_.model).max_range_m;
  double r = 30000.0, half_span = 29000.0;
  std::optional<Hit> hit;
  Vec3 unit{};
  Vec3 origin{};
  double counts_per_m = 0;
  for (int pass = 0; pass < (two_point_ ? 2 : 1); ++pass) {
    const double ra = std::max(r - half_span, 0.0), rb = r + half_span;
    const Vec3 pa = world_from_lidar.apply(to_vec(g.point_at(laser, azimuth, ra)));
    const Vec3 pb = world_from_lidar.apply(to_vec(g.point_at(laser, azimuth, rb)));
    const Vec3 chord = pb - pa;
    const double length = norm(chord);
    if (length <= 0) return 0;
    unit = chord * (1.0 / length);
    counts_per_m = (rb - ra) / length;
    origin = pa - unit * (ra / counts_per_m);  // where raw distance 0 would be
    ++rays_cast_;
    hit = world.cast(origin, unit, max_range + 5.0);
    if (!hit) return 0;
    r = hit->distance_m * counts_per_m;
    half_span = 200.0;
  }
  if (unit_uniform(splitmix(noise_key ^ 0xD1B54A32D192ED03ull)) < rig_.noise.dropout_probability)
    return 0;
  const double noisy_m = hit->distance_m + rig_.noise.range_sigma_m * standard_normal(noise_key);
  const double raw = std::round(noisy_m * counts_per_m);
  if (raw < 1.0 || raw > 65535.0) return 0;
  const double range_m = raw * rig_.calibration.distance_resolution_m +
                         rig_.calibration.lasers[static_cast<std::size_t>(laser)].dist_correction_m;
  if (range_m < 0.5 || range_m > max_range) return 0;
  // Lambertian-like falloff with the incidence angle.
  const double cos_incidence = std::fabs(dot(hit->normal, unit));
  const double value = hit->material.reflectivity * (0.3 + 0.7 * cos_incidence);
  intensity = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
  return static_cast<std::uint16_t>(raw);
}

void LidarRenderer::data_packet(std::int64_t utc_ns, const RayCaster& world, const PoseAtTime& pose,
                                std::span<std::uint8_t, lidar::kDataPacketBytes> out) const {
  lidar::DataPacket packet = spin_.packet_frame(utc_ns);
  const lidar::VelodyneDecoder& g = spin_.geometry();
  lidar::FiringAzimuths azimuths;
  g.firing_azimuths(packet, azimuths);
  const std::uint64_t packet_key =
      splitmix(rig_.seed ^ splitmix(static_cast<std::uint64_t>(utc_ns)));
  // Each firing sees the car where it is at that firing's time (motion during the sweep); an
  // HDL-64E column fires at once, so the pose is looked up only when the time changes.
  std::int64_t pose_time = -1;
  Pose world_from_lidar;
  for (int b = 0; b < lidar::kBlocksPerPacket; ++b) {
    lidar::RawBlock& block = packet.blocks[b];
    for (int r = 0; r < lidar::kReturnsPerBlock; ++r) {
      const int laser = lidar::VelodyneDecoder::laser_of(block, r, rig_.model);
      const auto t = utc_ns + static_cast<std::int64_t>(
                                  std::llround(g.firing_offset_us(packet, b, r) * 1000.0));
      if (t != pose_time) {
        world_from_lidar = pose(t) * rig_.vehicle_from_lidar;
        pose_time = t;
      }
      std::uint8_t intensity = 0;
      const std::uint16_t raw =
          raw_range(laser, azimuths[b][r], world_from_lidar, world,
                    packet_key + static_cast<std::uint64_t>(b * 32 + r), intensity);
      block.returns[r] = {raw, raw ? intensity : std::uint8_t{0}};
    }
  }
  lidar::encode_data_packet(packet, out);
}

}  // namespace zeus::sim_world
