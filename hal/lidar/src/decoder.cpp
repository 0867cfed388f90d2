#include "zeus/lidar/decoder.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>

namespace zeus::lidar {
namespace {

// decode_block reads a RawReturn as one little-endian word: distance bits 0-15, intensity 16-23.
static_assert(sizeof(RawReturn) == 4 && offsetof(RawReturn, distance) == 0 &&
              offsetof(RawReturn, intensity) == 2);
static_assert(std::endian::native == std::endian::little);
// decode_block writes ring, return_type, laser_id as one little-endian word (point_tail).
static_assert(offsetof(LidarPoint, return_type) == offsetof(LidarPoint, ring) + 2 &&
              offsetof(LidarPoint, laser_id) == offsetof(LidarPoint, ring) + 3 &&
              sizeof(LidarPoint::ring) == 2);
// decode_block copies x y z intensity as one 16-byte group.
static_assert(offsetof(LidarPoint, y) == offsetof(LidarPoint, x) + 4 &&
              offsetof(LidarPoint, z) == offsetof(LidarPoint, x) + 8 &&
              offsetof(LidarPoint, intensity) == offsetof(LidarPoint, x) + 12);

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

// Azimuth advance of a lane's firing within its column (fraction: VelodyneDecoder's
// lane_fraction_); one expression for decode and encode (the simulator uses firing_azimuths).
// Both factors are non-negative, so truncating x + 0.5 rounds to nearest, and vectorises.
inline int interpolated_offset(float step, float fraction) {
  return static_cast<int>(step * fraction + 0.5f);  // NOLINT(bugprone-incorrect-roundings)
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
  if (const std::optional<std::string> misfit = calibration_misfit(calibration_, model))
    throw CalibrationError(*misfit);
  calibration_.truncate(needed);
  laser_count_ = timing_.lasers;
  const std::vector<std::uint16_t> ring = calibration_.rings();
  LaserTables& t = lasers_;
  // Slot s holds laser s % lasers: VLP-16 slots 16..31 repeat lasers 0..15 (see kSlots).
  const std::size_t slots = std::max<std::size_t>(needed, kReturnsPerBlock);
  for (std::size_t id = 0; id < slots; ++id) {
    const std::size_t laser = id % needed;
    const LaserCorrection& c = calibration_.lasers[laser];
    t.cos_vert[id] = static_cast<float>(std::cos(c.vert_correction_rad));
    t.sin_vert[id] = static_cast<float>(std::sin(c.vert_correction_rad));
    t.cos_rot[id] = static_cast<float>(std::cos(c.rot_correction_rad));
    t.sin_rot[id] = static_cast<float>(std::sin(c.rot_correction_rad));
    t.dist_correction[id] = static_cast<float>(c.dist_correction_m);
    t.vert_offset_sin[id] = static_cast<float>(c.vert_offset_m * std::sin(c.vert_correction_rad));
    t.vert_offset_cos[id] = static_cast<float>(c.vert_offset_m * std::cos(c.vert_correction_rad));
    t.horiz_offset[id] = static_cast<float>(c.horiz_offset_m);
    if (c.two_pt_correction_available) {
      // corr_x = (dc - dcx) * (xx - 2.4) / (25.04 - 2.4) + dcx - dc, folded into k*(xx-ref)+c.
      // Without two-point data k = c = 0 and the correction adds exactly nothing.
      t.kx[id] = static_cast<float>((c.dist_correction_m - c.dist_correction_x_m) /
                                    (kTwoPtFar_m - kTwoPtNearX_m));
      t.cx[id] = static_cast<float>(c.dist_correction_x_m - c.dist_correction_m);
      t.ky[id] = static_cast<float>((c.dist_correction_m - c.dist_correction_y_m) /
                                    (kTwoPtFar_m - kTwoPtNearY_m));
      t.cy[id] = static_cast<float>(c.dist_correction_y_m - c.dist_correction_m);
    }
    if (c.focal_slope != 0.0 || c.focal_distance_m != 0.0) {
      // The manual's focal offset uses distances in the raw 2 mm counts' full scale (131 m).
      const double focal_ratio = 1.0 - c.focal_distance_m / (65535.0 * 0.002);
      t.focal_offset[id] = static_cast<float>(256.0 * focal_ratio * focal_ratio);
      t.focal_slope[id] = static_cast<float>(c.focal_slope);
      t.min_intensity[id] = static_cast<float>(c.min_intensity);
      t.max_intensity[id] = static_cast<float>(c.max_intensity);
    } else {
      // Slope 0 and the full 0..255 clamp leave the raw intensity unchanged.
      t.min_intensity[id] = 0.0f;
      t.max_intensity[id] = 255.0f;
    }
    t.point_tail[id] = ring[laser] | (static_cast<std::uint32_t>(laser) << 24);
  }
  beams_.reserve(needed);
  for (const LaserCorrection& c : calibration_.lasers) {
    Beam& b = beams_.emplace_back();
    b.resolution_m_ = calibration_.distance_resolution_m;
    b.dist_correction_m_ = c.dist_correction_m;
    b.cos_v_ = std::cos(c.vert_correction_rad);
    b.sin_v_ = std::sin(c.vert_correction_rad);
    b.vert_offset_m_ = c.vert_offset_m;
    b.horiz_offset_m_ = c.horiz_offset_m;
    b.two_point_ = c.two_pt_correction_available;
    b.dist_correction_x_m_ = c.dist_correction_x_m;
    b.dist_correction_y_m_ = c.dist_correction_y_m;
  }
  // Lasers of a firing group share a firing: lane r fires k = r / group laser periods after
  // the column's first firing (k = 0 for every lane of an HDL-64E column).
  const float laser_over_block =
      static_cast<float>(timing_.laser_period_us / timing_.block_period_us);
  for (int lane = 0; lane < kReturnsPerBlock; ++lane) {
    const int group = lane / timing_.lasers_per_firing_group;  // firing group of the lane
    const auto k = static_cast<float>(group);
    lane_fraction_[lane] = k * laser_over_block;
    lane_dt_us_[lane] = k * static_cast<float>(timing_.laser_period_us);
  }
  const int lanes_per_column = kReturnsPerBlock / timing_.sequences_per_block;
  lanes_fire_together_ = timing_.lasers_per_firing_group >= lanes_per_column;
  const bool two_point =
      std::any_of(calibration_.lasers.begin(), calibration_.lasers.end(),
                  [](const LaserCorrection& c) { return c.two_pt_correction_available; });
  const bool focal = std::any_of(
      calibration_.lasers.begin(), calibration_.lasers.end(),
      [](const LaserCorrection& c) { return c.focal_slope != 0.0 || c.focal_distance_m != 0.0; });
  block_decoder_ = block_decoder_for<32>(two_point, focal);
  column_decoder_ =
      lanes_per_column == 16 ? block_decoder_for<16>(two_point, focal) : block_decoder_;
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
      c.block_azimuth = static_cast<std::uint16_t>(azimuth);
      c.step_fraction = static_cast<float>(s) / static_cast<float>(sequences);
      c.azimuth =
          wrap_azimuth(azimuth + interpolated_offset(static_cast<float>(step), c.step_fraction));
      c.azimuth_step = static_cast<std::uint16_t>(step);
      c.offset_us = static_cast<float>(bc * timing_.block_period_us +
                                       s * timing_.block_period_us / sequences);
    }
  }
  return count;
}

double VelodyneDecoder::lane_offset_us(const Column& c, int lane) const {
  const int in_sequence = lane / timing_.lasers_per_firing_group;
  return c.offset_us + in_sequence * timing_.laser_period_us;
}

double VelodyneDecoder::firing_offset_us(const DataPacket& packet, int block,
                                         int return_index) const {
  Columns cols;
  const int n = columns(packet, cols);
  for (int i = 0; i < n; ++i) {
    const Column& c = cols[i];
    if (block >= c.first_block && block < c.first_block + c.block_count &&
        return_index >= c.first_return && return_index < c.first_return + c.return_count)
      return lane_offset_us(c, return_index - c.first_return);
  }
  return 0.0;
}

void VelodyneDecoder::firing_offsets_us(const DataPacket& packet, FiringOffsets& out) const {
  for (auto& block : out) block.fill(0.0);
  // The columns partition the packet's returns, so each return is written once.
  Columns cols;
  const int n = columns(packet, cols);
  for (int i = 0; i < n; ++i) {
    const Column& c = cols[i];
    for (int b = c.first_block; b < c.first_block + c.block_count; ++b)
      for (int lane = 0; lane < c.return_count; ++lane)
        out[b][c.first_return + lane] = lane_offset_us(c, lane);
  }
}

void VelodyneDecoder::firing_azimuths(const DataPacket& packet, FiringAzimuths& out) const {
  Columns cols;
  const int n = columns(packet, cols);
  for (int i = 0; i < n; ++i) {
    const Column& c = cols[i];
    const auto step = static_cast<float>(c.azimuth_step);
    for (int b = c.first_block; b < c.first_block + c.block_count; ++b)
      for (int lane = 0; lane < c.return_count; ++lane)
        out[b][c.first_return + lane] = wrap_azimuth(
            c.block_azimuth + interpolated_offset(step, c.step_fraction + lane_fraction_[lane]));
  }
}

std::size_t VelodyneDecoder::decode(const DataPacket& packet, float time_base_s,
                                    std::vector<LidarPoint>& out) const {
  Columns cols;
  const int n = columns(packet, cols);
  return decode_columns(packet, cols, 0, n, time_base_s, out);
}

// The lanes of a run (up to a block's 32 returns): the firing azimuth before the laser's
// rotational correction, and the time relative to the cloud. Shared by a column's blocks
// (HDL-64E upper + lower, dual-return last + strongest).
struct VelodyneDecoder::LaneFirings {
  std::array<float, kReturnsPerBlock> cos_az, sin_az, time_s;
};

void VelodyneDecoder::fill_firings(const Column& c, float time_base_s, LaneFirings& lanes,
                                   int offset) const {
  const AzimuthTables& tab = tables();
  const int count = c.return_count;
  if (lanes_fire_together_) {
    std::fill_n(lanes.cos_az.begin() + offset, count, tab.cos[c.azimuth]);
    std::fill_n(lanes.sin_az.begin() + offset, count, tab.sin[c.azimuth]);
    std::fill_n(lanes.time_s.begin() + offset, count, time_base_s + c.offset_us * 1e-6f);
    return;
  }
  // Interpolated within the column: VLP and HDL-32E lasers fire one after another. Indices
  // and times first (vectorised), then the table lookups (a gather, one lane at a time).
  const auto step = static_cast<float>(c.azimuth_step);
  std::array<std::int32_t, kReturnsPerBlock> index;
  for (int i = 0; i < count; ++i) {
    const int azimuth =
        c.block_azimuth + interpolated_offset(step, c.step_fraction + lane_fraction_[i]);
    index[i] = azimuth >= kAzimuthCount ? azimuth - kAzimuthCount : azimuth;
  }
  for (int i = 0; i < count; ++i)
    lanes.time_s[offset + i] = time_base_s + (c.offset_us + lane_dt_us_[i]) * 1e-6f;
  for (int i = 0; i < count; ++i) {
    lanes.cos_az[offset + i] = tab.cos[index[i]];
    lanes.sin_az[offset + i] = tab.sin[index[i]];
  }
}

// One block's run of returns: lane i is slot `first_slot + i`, so every table read is
// contiguous and the geometry loop has no branch; the compiler vectorises it (SSE2: 4 lanes
// at a time). Its outputs are locals, which the compiler knows alias nothing. The arithmetic is
// the ROS velodyne_pointcloud form in float; its rounding stays far below the 2 mm range count
// (the simulator round trip checks it against the double `point_at`).
template <int kLanes, bool kTwoPoint, bool kFocal>
LidarPoint* VelodyneDecoder::decode_block(const RawReturn* returns, int first_slot,
                                          const LaneFirings& lanes, std::uint8_t return_type,
                                          LidarPoint* dst) const {
  // One base (the tables) and one index (the laser) address every term: a pointer per term
  // would not fit the registers.
  const LaserTables& t = lasers_;
  const float resolution = resolution_m_, min_range = min_range_m_, max_range = max_range_m_;

  // The raw returns as floats first. Each RawReturn is read as one 32-bit word (distance in
  // the low half, intensity above it) so the loop vectorises; field by field it does not.
  std::array<float, kLanes> raw_distance, raw_intensity;
  for (int i = 0; i < kLanes; ++i) {
    std::uint32_t word;
    std::memcpy(&word, &returns[i], sizeof word);
    raw_distance[i] = static_cast<float>(static_cast<std::int32_t>(word & 0xFFFFu));
    raw_intensity[i] = static_cast<float>(static_cast<std::int32_t>((word >> 16) & 0xFFu));
  }
  // x y z intensity of each lane, in LidarPoint's order, so compaction copies 16 bytes a point.
  std::array<std::array<float, 4>, kLanes> xyzi;
  std::array<std::int32_t, kLanes> keep;  // 1 = a return within the range limits
  for (int i = 0; i < kLanes; ++i) {
    const int l = first_slot + i;
    const float distance = raw_distance[i] * resolution + t.dist_correction[l];
    keep[i] = (raw_distance[i] != 0.0f) & (distance >= min_range) & (distance <= max_range);
    // Beam azimuth: firing azimuth minus the laser's rotational correction (angle difference,
    // exact, where a table index offset would round the correction to 0.01 deg).
    const float ca = lanes.cos_az[i], sa = lanes.sin_az[i];
    const float cos_a = ca * t.cos_rot[l] + sa * t.sin_rot[l];
    const float sin_a = sa * t.cos_rot[l] - ca * t.sin_rot[l];
    float dx = distance, dy = distance;
    if constexpr (kTwoPoint) {
      // Two-point correction: the range offset depends on the point's |x| and |y|.
      const float xy = distance * t.cos_vert[l] - t.vert_offset_sin[l];
      const float xx = std::fabs(xy * sin_a - t.horiz_offset[l] * cos_a);
      const float yy = std::fabs(xy * cos_a + t.horiz_offset[l] * sin_a);
      dx = distance + t.kx[l] * (xx - static_cast<float>(kTwoPtNearX_m)) + t.cx[l];
      dy = distance + t.ky[l] * (yy - static_cast<float>(kTwoPtNearY_m)) + t.cy[l];
    }
    const float vx =
        (dx * t.cos_vert[l] - t.vert_offset_sin[l]) * sin_a - t.horiz_offset[l] * cos_a;
    const float vy =
        (dy * t.cos_vert[l] - t.vert_offset_sin[l]) * cos_a + t.horiz_offset[l] * sin_a;
    const float vz = dy * t.sin_vert[l] + t.vert_offset_cos[l];
    // Velodyne frame (y forward, x right) to x forward, y left.
    xyzi[i][0] = vy;
    xyzi[i][1] = -vx;
    xyzi[i][2] = vz;
    if constexpr (kFocal) {
      // Focal intensity compensation, clamped to the laser's range.
      const float ratio = 1.0f - raw_distance[i] / 65535.0f;
      const float compensated =
          raw_intensity[i] +
          t.focal_slope[l] * std::fabs(t.focal_offset[l] - 256.0f * ratio * ratio);
      xyzi[i][3] = std::min(std::max(compensated, t.min_intensity[l]), t.max_intensity[l]);
    } else {
      xyzi[i][3] = raw_intensity[i];
    }
  }
  // Compaction: every lane is written, the cursor only advances over kept ones (no branch; the
  // caller's buffer holds every return of a packet, so a dropped lane's write stays inside it).
  const std::uint32_t return_bits = static_cast<std::uint32_t>(return_type) << 16;
  for (int i = 0; i < kLanes; ++i) {
    std::memcpy(&dst->x, xyzi[i].data(), sizeof xyzi[i]);
    dst->time_s = lanes.time_s[i];
    const std::uint32_t tail = t.point_tail[first_slot + i] | return_bits;
    std::memcpy(&dst->ring, &tail, sizeof tail);  // ring, return_type, laser_id
    dst += keep[i];
  }
  return dst;
}

template <int kLanes>
VelodyneDecoder::BlockDecoder VelodyneDecoder::block_decoder_for(bool two_point, bool focal) {
  if (two_point)
    return focal ? &VelodyneDecoder::decode_block<kLanes, true, true>
                 : &VelodyneDecoder::decode_block<kLanes, true, false>;
  return focal ? &VelodyneDecoder::decode_block<kLanes, false, true>
               : &VelodyneDecoder::decode_block<kLanes, false, false>;
}

std::size_t VelodyneDecoder::decode_columns(const DataPacket& packet, const Columns& cols,
                                            int first, int last, float time_base_s,
                                            std::vector<LidarPoint>& out) const {
  const ReturnMode mode = return_mode(packet);
  const bool dual = mode == ReturnMode::kDual;
  // Points go to a stack buffer through a plain pointer (the compiler keeps it in a register;
  // through the vector it reloads end() after every store), then in one copy to `out`.
  std::array<LidarPoint, kBlocksPerPacket * kReturnsPerBlock> buffer;
  LidarPoint* dst = buffer.data();
  LaneFirings lanes;
  for (int ci = first; ci < last; ++ci) {
    const Column& c = cols[ci];
    fill_firings(c, time_base_s, lanes, 0);
    // A single-return VLP-16 block holds two columns (firing sequences); when both are
    // decoded, its 32 returns go through in one run (same point order as column by column).
    BlockDecoder decoder = column_decoder_;
    if (c.return_count < kReturnsPerBlock && c.first_return == 0 && c.block_count == 1 &&
        ci + 1 < last && cols[ci + 1].first_block == c.first_block) {
      fill_firings(cols[ci + 1], time_base_s, lanes, c.return_count);
      decoder = block_decoder_;
      ++ci;
    }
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
      const int first_slot =
          (is_hdl64(model_) && block.flag == kLowerBlockFlag ? 32 : 0) + c.first_return;
      dst = (this->*decoder)(&block.returns[c.first_return], first_slot, lanes, return_type, dst);
    }
  }
  const auto kept = static_cast<std::size_t>(dst - buffer.data());
  out.insert(out.end(), buffer.data(), dst);
  return kept;
}

Point3 VelodyneDecoder::point_at(int laser, std::uint16_t azimuth_cdeg, double raw_distance) const {
  return beam(laser, azimuth_cdeg).at(raw_distance);
}

Beam VelodyneDecoder::beam(int laser, std::uint16_t azimuth_cdeg) const {
  Beam b = beams_.at(static_cast<std::size_t>(laser));
  const double rot_correction =
      calibration_.lasers[static_cast<std::size_t>(laser)].rot_correction_rad;
  const double azimuth = azimuth_cdeg * (M_PI / 18000.0) - rot_correction;
  b.cos_a_ = std::cos(azimuth);
  b.sin_a_ = std::sin(azimuth);
  return b;
}

bool Beam::straight_between(double raw_a, double raw_b) const {
  if (!two_point_) return true;
  // The terms inside at()'s two fabs, each linear in the distance: without a sign change
  // between the ends there is none in between.
  auto same_sign = [&](auto term) {
    const double a = term(raw_a * resolution_m_ + dist_correction_m_);
    const double b = term(raw_b * resolution_m_ + dist_correction_m_);
    return (a > 0 && b > 0) || (a < 0 && b < 0);
  };
  const double cos_a = cos_a_, sin_a = sin_a_, cos_v = cos_v_, sin_v = sin_v_;
  const double vo = vert_offset_m_, ho = horiz_offset_m_;
  return same_sign([&](double d) { return (d * cos_v - vo * sin_v) * sin_a - ho * cos_a; }) &&
         same_sign([&](double d) { return (d * cos_v - vo * sin_v) * cos_a + ho * sin_a; });
}

Point3 Beam::at(double raw_distance) const {
  const double distance = raw_distance * resolution_m_ + dist_correction_m_;
  const double cos_a = cos_a_, sin_a = sin_a_, cos_v = cos_v_, sin_v = sin_v_;
  const double vo = vert_offset_m_, ho = horiz_offset_m_;
  double dx = distance, dy = distance;
  if (two_point_) {
    const double xy = distance * cos_v - vo * sin_v;
    const double xx = std::fabs(xy * sin_a - ho * cos_a);
    const double yy = std::fabs(xy * cos_a + ho * sin_a);
    dx += (dist_correction_m_ - dist_correction_x_m_) * (xx - kTwoPtNearX_m) /
              (kTwoPtFar_m - kTwoPtNearX_m) +
          dist_correction_x_m_ - dist_correction_m_;
    dy += (dist_correction_m_ - dist_correction_y_m_) * (yy - kTwoPtNearY_m) /
              (kTwoPtFar_m - kTwoPtNearY_m) +
          dist_correction_y_m_ - dist_correction_m_;
  }
  const double vx = (dx * cos_v - vo * sin_v) * sin_a - ho * cos_a;
  const double vy = (dy * cos_v - vo * sin_v) * cos_a + ho * sin_a;
  const double vz = dy * sin_v + vo * cos_v;
  return {vy, -vx, vz};
}

double VelodyneDecoder::intensity_at(int laser, double raw_distance,
                                     std::uint8_t raw_intensity) const {
  const auto id = static_cast<std::size_t>(laser);
  if (laser < 0 || laser >= laser_count_)
    throw std::out_of_range("laser " + std::to_string(laser) + " out of range");
  const double ratio = 1.0 - raw_distance / 65535.0;
  const double intensity =
      raw_intensity +
      lasers_.focal_slope[id] * std::fabs(lasers_.focal_offset[id] - 256.0 * ratio * ratio);
  return std::fmin(std::fmax(intensity, lasers_.min_intensity[id]), lasers_.max_intensity[id]);
}

}  // namespace zeus::lidar
