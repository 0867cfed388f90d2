#include "zeus/lidar/decoder.hpp"

#include <cmath>
#include <string>

namespace zeus::lidar {
namespace {

struct AzimuthTables {
  std::array<float, kAzimuthCount> cos{}, sin{};
  AzimuthTables() {
    for (int i = 0; i < kAzimuthCount; ++i) {
      const double angle = i * (M_PI / 18000.0);
      cos[i] = static_cast<float>(std::cos(angle));
      sin[i] = static_cast<float>(std::sin(angle));
    }
  }
};
const AzimuthTables& tables() {
  static const AzimuthTables instance;
  return instance;
}

// Velodyne's two-point correction reference distances (HDL-64E manual).
constexpr double kTwoPtNearX_m = 2.4, kTwoPtNearY_m = 1.93, kTwoPtFar_m = 25.04;

// Azimuth advance of the k-th firing of a column; one expression for decode and encode.
inline int interpolated_offset(std::uint16_t step, int k, float laser_over_block) {
  return static_cast<int>(static_cast<float>(step) * (static_cast<float>(k) * laser_over_block) +
                          0.5f);
}

std::uint16_t wrap_azimuth(int azimuth) {
  azimuth %= kAzimuthCount;
  if (azimuth < 0) azimuth += kAzimuthCount;
  return static_cast<std::uint16_t>(azimuth);
}

}  // namespace

const std::array<float, kAzimuthCount>& azimuth_cos_table() {
  return tables().cos;
}
const std::array<float, kAzimuthCount>& azimuth_sin_table() {
  return tables().sin;
}

VelodyneDecoder::VelodyneDecoder(Model model, Calibration calibration, DecoderOptions options)
    : model_(model),
      timing_(timing(model)),
      calibration_(std::move(calibration)),
      options_(options) {
  const auto needed = static_cast<std::size_t>(timing_.lasers);
  if (calibration_.lasers.size() < needed)
    throw CalibrationError(calibration_.source + ": " + std::string(to_string(model)) + " needs " +
                           std::to_string(needed) + " lasers, calibration has " +
                           std::to_string(calibration_.lasers.size()));
  calibration_.truncate(needed);
  const std::vector<std::uint16_t> ring = calibration_.rings();
  for (std::size_t id = 0; id < needed; ++id) {
    const LaserCorrection& c = calibration_.lasers[id];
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
    // corr_x = (dc - dcx) * (xx - 2.4) / (25.04 - 2.4) + dcx - dc, folded into k*(xx-ref)+c.
    t.kx = static_cast<float>((c.dist_correction_m - c.dist_correction_x_m) /
                              (kTwoPtFar_m - kTwoPtNearX_m));
    t.cx = static_cast<float>(c.dist_correction_x_m - c.dist_correction_m);
    t.ky = static_cast<float>((c.dist_correction_m - c.dist_correction_y_m) /
                              (kTwoPtFar_m - kTwoPtNearY_m));
    t.cy = static_cast<float>(c.dist_correction_y_m - c.dist_correction_m);
    t.focal = c.focal_slope != 0.0 || c.focal_distance_m != 0.0;
    // The manual's focal offset uses distances in the raw 2 mm counts' full scale (131 m).
    const double focal_ratio = 1.0 - c.focal_distance_m / (65535.0 * 0.002);
    t.focal_offset = static_cast<float>(256.0 * focal_ratio * focal_ratio);
    t.focal_slope = static_cast<float>(c.focal_slope);
    t.min_intensity = static_cast<float>(c.min_intensity);
    t.max_intensity = static_cast<float>(c.max_intensity);
    t.ring = ring[id];
    lasers_.push_back(t);
  }
  resolution_m_ = static_cast<float>(calibration_.distance_resolution_m);
  min_range_m_ = static_cast<float>(options_.min_range_m);
  max_range_m_ =
      static_cast<float>(options_.max_range_m > 0 ? options_.max_range_m : timing_.max_range_m);
}

ReturnMode VelodyneDecoder::return_mode(const DataPacket& packet) const {
  if (is_hdl64(model_)) return options_.hdl64_return_mode;
  switch (packet.factory_return) {
    case static_cast<std::uint8_t>(ReturnMode::kLast):
      return ReturnMode::kLast;
    case static_cast<std::uint8_t>(ReturnMode::kDual):
      return ReturnMode::kDual;
    default:
      return ReturnMode::kStrongest;
  }
}

int VelodyneDecoder::laser_of(const RawBlock& block, int return_index, Model model) {
  if (is_hdl64(model) && block.flag == kLowerBlockFlag) return return_index + 32;
  if (model == Model::kVlp16) return return_index % 16;  // two sequences per block
  return return_index;
}

int VelodyneDecoder::columns(const DataPacket& packet, Columns& out) const {
  const bool dual = return_mode(packet) == ReturnMode::kDual;
  // Blocks that share one firing: upper+lower (HDL-64E) or last+strongest (dual return).
  const int blocks_per_column = (is_hdl64(model_) || dual) ? 2 : 1;
  const int block_columns = kBlocksPerPacket / blocks_per_column;
  const int sequences = timing_.sequences_per_block;
  const int returns_per_sequence = kReturnsPerBlock / sequences;
  int count = 0;
  for (int bc = 0; bc < block_columns; ++bc) {
    const int block = bc * blocks_per_column;
    const int azimuth = packet.blocks[block].azimuth;
    int step;
    if (bc + 1 < block_columns) {
      step = packet.blocks[block + blocks_per_column].azimuth - azimuth;
    } else if (bc > 0) {
      step = azimuth - packet.blocks[block - blocks_per_column].azimuth;
    } else {
      step = 0;
    }
    step = wrap_azimuth(step);
    if (step > 1000) step = 0;  // a glitch, not rotation: do not interpolate across it
    for (int s = 0; s < sequences; ++s) {
      Column& c = out[count++];
      c.first_block = static_cast<std::uint8_t>(block);
      c.block_count = static_cast<std::uint8_t>(blocks_per_column);
      c.first_return = static_cast<std::uint8_t>(s * returns_per_sequence);
      c.return_count = static_cast<std::uint8_t>(returns_per_sequence);
      c.azimuth = wrap_azimuth(azimuth + (step * s) / sequences);
      c.azimuth_step = static_cast<std::uint16_t>(step);
      c.offset_us = static_cast<float>(bc * timing_.block_period_us +
                                       s * timing_.block_period_us / sequences);
    }
  }
  return count;
}

double VelodyneDecoder::firing_offset_us(const DataPacket& packet, int block,
                                         int return_index) const {
  Columns cols;
  const int n = columns(packet, cols);
  for (int i = 0; i < n; ++i) {
    const Column& c = cols[i];
    if (block >= c.first_block && block < c.first_block + c.block_count &&
        return_index >= c.first_return && return_index < c.first_return + c.return_count) {
      const int in_sequence = (return_index - c.first_return) / timing_.lasers_per_firing_group;
      return c.offset_us + in_sequence * timing_.laser_period_us;
    }
  }
  return 0.0;
}

void VelodyneDecoder::firing_azimuths(const DataPacket& packet, FiringAzimuths& out) const {
  Columns cols;
  const int n = columns(packet, cols);
  const float laser_over_block =
      static_cast<float>(timing_.laser_period_us / timing_.block_period_us);
  for (int i = 0; i < n; ++i) {
    const Column& c = cols[i];
    for (int b = c.first_block; b < c.first_block + c.block_count; ++b)
      for (int r = c.first_return; r < c.first_return + c.return_count; ++r) {
        const int k = (r - c.first_return) / timing_.lasers_per_firing_group;
        out[b][r] =
            wrap_azimuth(c.azimuth + interpolated_offset(c.azimuth_step, k, laser_over_block));
      }
  }
}

std::size_t VelodyneDecoder::decode(const DataPacket& packet, float time_base_s,
                                    std::vector<LidarPoint>& out) const {
  Columns cols;
  const int n = columns(packet, cols);
  return decode_columns(packet, cols, 0, n, time_base_s, out);
}

std::size_t VelodyneDecoder::decode_columns(const DataPacket& packet, const Columns& cols,
                                            int first, int last, float time_base_s,
                                            std::vector<LidarPoint>& out) const {
  const AzimuthTables& tab = tables();
  const ReturnMode mode = return_mode(packet);
  const bool dual = mode == ReturnMode::kDual;
  // Points go to a stack buffer through a plain pointer (the compiler keeps it in a register;
  // through the vector it reloads end() after every store), then in one copy to `out`.
  std::array<LidarPoint, kBlocksPerPacket * kReturnsPerBlock> buffer;
  LidarPoint* dst = buffer.data();
  const float laser_over_block =
      static_cast<float>(timing_.laser_period_us / timing_.block_period_us);
  const float laser_period = static_cast<float>(timing_.laser_period_us);
  const int group = timing_.lasers_per_firing_group;
  for (int ci = first; ci < last; ++ci) {
    const Column& c = cols[ci];
    for (int b = c.first_block; b < c.first_block + c.block_count; ++b) {
      // Dual-return columns: the first block holds the last return, the second the strongest.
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
      const int laser_base = (is_hdl64(model_) && block.flag == kLowerBlockFlag) ? 32 : 0;
      for (int r = c.first_return; r < c.first_return + c.return_count; ++r) {
        const RawReturn raw = block.returns[r];
        if (raw.distance == 0) continue;
        const int laser = laser_base + (r - c.first_return);
        const LaserTable& L = lasers_[laser];
        const float distance = static_cast<float>(raw.distance) * resolution_m_ + L.dist_correction;
        if (distance < min_range_m_ || distance > max_range_m_) continue;
        const int k = (r - c.first_return) / group;
        const float dt = static_cast<float>(k) * laser_period;
        int azimuth = c.azimuth + interpolated_offset(c.azimuth_step, k, laser_over_block);
        if (azimuth >= kAzimuthCount) azimuth -= kAzimuthCount;
        const float ca = tab.cos[azimuth], sa = tab.sin[azimuth];
        // Beam azimuth: firing azimuth minus the laser's rotational correction.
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
        // Velodyne frame (y forward, x right) to x forward, y left.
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

Point3 VelodyneDecoder::point_at(int laser, std::uint16_t azimuth_cdeg, double raw_distance) const {
  const LaserCorrection& c = calibration_.lasers.at(static_cast<std::size_t>(laser));
  const double distance = raw_distance * calibration_.distance_resolution_m + c.dist_correction_m;
  const double azimuth = azimuth_cdeg * (M_PI / 18000.0) - c.rot_correction_rad;
  const double cos_a = std::cos(azimuth), sin_a = std::sin(azimuth);
  const double cos_v = std::cos(c.vert_correction_rad), sin_v = std::sin(c.vert_correction_rad);
  const double vo = c.vert_offset_m, ho = c.horiz_offset_m;
  double dx = distance, dy = distance;
  if (c.two_pt_correction_available) {
    const double xy = distance * cos_v - vo * sin_v;
    const double xx = std::fabs(xy * sin_a - ho * cos_a);
    const double yy = std::fabs(xy * cos_a + ho * sin_a);
    dx += (c.dist_correction_m - c.dist_correction_x_m) * (xx - kTwoPtNearX_m) /
              (kTwoPtFar_m - kTwoPtNearX_m) +
          c.dist_correction_x_m - c.dist_correction_m;
    dy += (c.dist_correction_m - c.dist_correction_y_m) * (yy - kTwoPtNearY_m) /
              (kTwoPtFar_m - kTwoPtNearY_m) +
          c.dist_correction_y_m - c.dist_correction_m;
  }
  const double vx = (dx * cos_v - vo * sin_v) * sin_a - ho * cos_a;
  const double vy = (dy * cos_v - vo * sin_v) * cos_a + ho * sin_a;
  const double vz = dy * sin_v + vo * cos_v;
  return {vy, -vx, vz};
}

double VelodyneDecoder::intensity_at(int laser, double raw_distance,
                                     std::uint8_t raw_intensity) const {
  const LaserTable& L = lasers_.at(static_cast<std::size_t>(laser));
  double intensity = raw_intensity;
  if (L.focal) {
    const double ratio = 1.0 - raw_distance / 65535.0;
    intensity += L.focal_slope * std::fabs(L.focal_offset - 256.0 * ratio * ratio);
    intensity = std::fmin(std::fmax(intensity, L.min_intensity), L.max_intensity);
  }
  return intensity;
}

}  // namespace zeus::lidar
