#include "reference_decoder.hpp"

#include <array>
#include <cmath>

namespace zeus::lidar::reference {
namespace {

constexpr double kTwoPtNearX_m = 2.4, kTwoPtNearY_m = 1.93, kTwoPtFar_m = 25.04;

// Non-negative, so truncating x + 0.5 rounds to nearest.
// The firing's azimuth advance from its block's azimuth: the column's place in the block plus
// the laser's, rounded once.
int interpolated_offset(std::uint16_t step, float column_fraction, int k, float laser_over_block) {
  const float offset =
      static_cast<float>(step) * (column_fraction + static_cast<float>(k) * laser_over_block);
  return static_cast<int>(offset + 0.5f);  // NOLINT(bugprone-incorrect-roundings)
}

}  // namespace

ScalarDecoder::ScalarDecoder(Model model, const Calibration& calibration, DecoderOptions options)
    : columns_(model, calibration, options), timing_(timing(model)), options_(options) {
  const Calibration& cal = columns_.calibration();
  const std::vector<std::uint16_t> ring = cal.rings();
  for (std::size_t id = 0; id < cal.lasers.size(); ++id) {
    const LaserCorrection& c = cal.lasers[id];
    LaserTable t{};
    t.cos_vert = static_cast<float>(std::cos(c.vert_correction_rad));
    t.sin_vert = static_cast<float>(std::sin(c.vert_correction_rad));
    t.cos_rot = static_cast<float>(std::cos(c.rot_correction_rad));
    t.sin_rot = static_cast<float>(std::sin(c.rot_correction_rad));
    t.dist_correction = static_cast<float>(c.dist_correction_m);
    t.vert_offset_sin = static_cast<float>(c.vert_offset_m * std::sin(c.vert_correction_rad));
    t.vert_offset_cos = static_cast<float>(c.vert_offset_m * std::cos(c.vert_correction_rad));
    t.horiz_offset = static_cast<float>(c.horiz_offset_m);
    t.two_pt = c.two_pt_correction_available;
    t.kx = static_cast<float>((c.dist_correction_m - c.dist_correction_x_m) /
                              (kTwoPtFar_m - kTwoPtNearX_m));
    t.cx = static_cast<float>(c.dist_correction_x_m - c.dist_correction_m);
    t.ky = static_cast<float>((c.dist_correction_m - c.dist_correction_y_m) /
                              (kTwoPtFar_m - kTwoPtNearY_m));
    t.cy = static_cast<float>(c.dist_correction_y_m - c.dist_correction_m);
    t.focal = c.focal_slope != 0.0 || c.focal_distance_m != 0.0;
    const double focal_ratio = 1.0 - c.focal_distance_m / (65535.0 * 0.002);
    t.focal_offset = static_cast<float>(256.0 * focal_ratio * focal_ratio);
    t.focal_slope = static_cast<float>(c.focal_slope);
    t.min_intensity = static_cast<float>(c.min_intensity);
    t.max_intensity = static_cast<float>(c.max_intensity);
    t.ring = ring[id];
    lasers_.push_back(t);
  }
  resolution_m_ = static_cast<float>(cal.distance_resolution_m);
  min_range_m_ = static_cast<float>(options_.min_range_m);
  max_range_m_ =
      static_cast<float>(options_.max_range_m > 0 ? options_.max_range_m : timing_.max_range_m);
}

std::size_t ScalarDecoder::decode(const DataPacket& packet, float time_base_s,
                                  std::vector<LidarPoint>& out) const {
  VelodyneDecoder::Columns cols;
  const int n = columns_.columns(packet, cols);
  const auto& cos_table = azimuth_cos_table();
  const auto& sin_table = azimuth_sin_table();
  const ReturnMode mode = columns_.return_mode(packet);
  const bool dual = mode == ReturnMode::kDual;
  std::array<LidarPoint, kBlocksPerPacket * kReturnsPerBlock> buffer;
  LidarPoint* dst = buffer.data();
  const float laser_over_block =
      static_cast<float>(timing_.laser_period_us / timing_.block_period_us);
  const float laser_period = static_cast<float>(timing_.laser_period_us);
  const int group = timing_.lasers_per_firing_group;
  for (int ci = 0; ci < n; ++ci) {
    const VelodyneDecoder::Column& c = cols[ci];
    for (int b = c.first_block; b < c.first_block + c.block_count; ++b) {
      std::uint8_t return_type = static_cast<std::uint8_t>(
          mode == ReturnMode::kLast ? ReturnType::kLast : ReturnType::kStrongest);
      if (dual) {
        const bool is_last = b == c.first_block;
        return_type =
            static_cast<std::uint8_t>(is_last ? ReturnType::kLast : ReturnType::kStrongest);
        if ((options_.returns == ReturnFilter::kStrongest && is_last) ||
            (options_.returns == ReturnFilter::kLast && !is_last))
          continue;
      }
      const RawBlock& block = packet.blocks[b];
      const int laser_base = (is_hdl64(columns_.model()) && block.flag == kLowerBlockFlag) ? 32 : 0;
      for (int r = c.first_return; r < c.first_return + c.return_count; ++r) {
        const RawReturn raw = block.returns[r];
        if (raw.distance == 0) continue;
        const int laser = laser_base + (r - c.first_return);
        const LaserTable& L = lasers_[laser];
        const float distance = static_cast<float>(raw.distance) * resolution_m_ + L.dist_correction;
        if (distance < min_range_m_ || distance > max_range_m_) continue;
        const int k = (r - c.first_return) / group;
        const float dt = static_cast<float>(k) * laser_period;
        int azimuth = c.block_azimuth +
                      interpolated_offset(c.azimuth_step, c.step_fraction, k, laser_over_block);
        if (azimuth >= kAzimuthCount) azimuth -= kAzimuthCount;
        const float ca = cos_table[azimuth], sa = sin_table[azimuth];
        const float cos_a = ca * L.cos_rot + sa * L.sin_rot;
        const float sin_a = sa * L.cos_rot - ca * L.sin_rot;
        float vx, vy, vz;
        if (L.two_pt) {
          const float xy = distance * L.cos_vert - L.vert_offset_sin;
          const float xx = std::fabs(xy * sin_a - L.horiz_offset * cos_a);
          const float yy = std::fabs(xy * cos_a + L.horiz_offset * sin_a);
          const float dx = distance + L.kx * (xx - static_cast<float>(kTwoPtNearX_m)) + L.cx;
          const float dy = distance + L.ky * (yy - static_cast<float>(kTwoPtNearY_m)) + L.cy;
          vx = (dx * L.cos_vert - L.vert_offset_sin) * sin_a - L.horiz_offset * cos_a;
          vy = (dy * L.cos_vert - L.vert_offset_sin) * cos_a + L.horiz_offset * sin_a;
          vz = dy * L.sin_vert + L.vert_offset_cos;
        } else {
          const float xy = distance * L.cos_vert - L.vert_offset_sin;
          vx = xy * sin_a - L.horiz_offset * cos_a;
          vy = xy * cos_a + L.horiz_offset * sin_a;
          vz = distance * L.sin_vert + L.vert_offset_cos;
        }
        float intensity = raw.intensity;
        if (L.focal) {
          const float ratio = 1.0f - static_cast<float>(raw.distance) / 65535.0f;
          intensity += L.focal_slope * std::fabs(L.focal_offset - 256.0f * ratio * ratio);
          intensity = std::fmin(std::fmax(intensity, L.min_intensity), L.max_intensity);
        }
        dst->x = vy;
        dst->y = -vx;
        dst->z = vz;
        dst->intensity = intensity;
        dst->time_s = time_base_s + (c.offset_us + dt) * 1e-6f;
        dst->ring = L.ring;
        dst->return_type = return_type;
        dst->laser_id = static_cast<std::uint8_t>(laser);
        ++dst;
      }
    }
  }
  const auto kept = static_cast<std::size_t>(dst - buffer.data());
  out.insert(out.end(), buffer.data(), dst);
  return kept;
}

}  // namespace zeus::lidar::reference
