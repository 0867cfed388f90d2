// Turns one Velodyne data packet into calibrated points. The geometry (ROS velodyne_pointcloud
// conventions: rotational/vertical corrections, distance and two-point x/y corrections, laser
// offsets, focal intensity compensation) is defined here once: the fast float path used on
// every packet and the double-precision `point_at` the simulator inverts for its encoder.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "zeus/lidar/calibration.hpp"
#include "zeus/lidar/model.hpp"
#include "zeus/lidar/packet.hpp"
#include "zeus/lidar/point_cloud.hpp"

namespace zeus::lidar {

struct DecoderOptions {
  ReturnFilter returns = ReturnFilter::kAll;
  double min_range_m = 0.4;  // closer returns are the sensor's own housing / noise
  double max_range_m = 0.0;  // 0 = the model's rated range
  // HDL-64E packets do not say which return they carry; dual mode is not decoded for them.
  ReturnMode hdl64_return_mode = ReturnMode::kStrongest;
};

struct Point3 {
  double x = 0, y = 0, z = 0;
};

// Which returns and at which azimuth each raw return of a packet is decoded with.
using FiringAzimuths = std::array<std::array<std::uint16_t, kReturnsPerBlock>, kBlocksPerPacket>;
// When each raw return of a packet fired, microseconds after the packet timestamp.
using FiringOffsets = std::array<std::array<double, kReturnsPerBlock>, kBlocksPerPacket>;

// One laser at one firing azimuth: the point it returns for any raw distance, in double
// precision (VelodyneDecoder::point_at). The laser's and the azimuth's sines and cosines are
// evaluated once, so an encoder inverting the beam evaluates it at many distances cheaply.
class Beam {
 public:
  Point3 at(double raw_distance) const;
  // Whether the points for raw distances in [raw_a, raw_b] lie on one straight line. They do
  // unless a two-point correction's |x| or |y| term changes sign in between (a kink, near the
  // sensor's x or y axis).
  bool straight_between(double raw_a, double raw_b) const;

 private:
  friend class VelodyneDecoder;
  double resolution_m_ = 0, dist_correction_m_ = 0;
  double cos_a_ = 1, sin_a_ = 0, cos_v_ = 1, sin_v_ = 0, vert_offset_m_ = 0, horiz_offset_m_ = 0;
  bool two_point_ = false;
  double dist_correction_x_m_ = 0, dist_correction_y_m_ = 0;
};

class VelodyneDecoder {
 public:
  // Throws CalibrationError when the calibration is not this model's (calibration_misfit).
  VelodyneDecoder(Model model, Calibration calibration, DecoderOptions options = {});

  Model model() const { return model_; }
  const Calibration& calibration() const { return calibration_; }
  std::uint16_t rings() const { return static_cast<std::uint16_t>(laser_count_); }

  // Return mode of a packet: its factory byte; HDL-64E packets carry a status field there, so
  // they report DecoderOptions::hdl64_return_mode.
  ReturnMode return_mode(const DataPacket& packet) const;

  // A firing column: lasers fired together at one azimuth (a VLP-16 block holds two; an
  // HDL-64E column spans an upper and a lower block; a dual-return column spans the last and
  // the strongest block). Revolutions are cut between columns.
  struct Column {
    std::uint16_t azimuth = 0;       // 0.01 deg, of the column's first firing (rounded)
    std::uint16_t azimuth_step = 0;  // 0.01 deg advance of the block to the next block
    // The block's own azimuth and where in the block's step the column fires (a VLP-16's
    // second sequence: 0.5): each firing's azimuth is interpolated from these and rounded
    // once, never from the already rounded column azimuth.
    std::uint16_t block_azimuth = 0;
    float step_fraction = 0;
    std::uint8_t first_block = 0;
    std::uint8_t block_count = 1;
    std::uint8_t first_return = 0;  // first return index used in each block
    std::uint8_t return_count = 32;
    float offset_us = 0;  // column's first firing after the packet timestamp
  };
  using Columns = std::array<Column, 2 * kBlocksPerPacket>;
  int columns(const DataPacket& packet, Columns& out) const;

  // Appends the kept points of columns [first, last) to `out`, each with time_s = time_base_s
  // + its firing offset in the packet. Returns how many were appended.
  std::size_t decode_columns(const DataPacket& packet, const Columns& cols, int first, int last,
                             float time_base_s, std::vector<LidarPoint>& out) const;
  // Every column of the packet.
  std::size_t decode(const DataPacket& packet, float time_base_s,
                     std::vector<LidarPoint>& out) const;

  // Azimuth each return of the packet is decoded with (interpolated within blocks).
  void firing_azimuths(const DataPacket& packet, FiringAzimuths& out) const;
  // Time of block/return's firing after the packet timestamp, microseconds.
  double firing_offset_us(const DataPacket& packet, int block, int return_index) const;
  // The same for every return of the packet at once.
  void firing_offsets_us(const DataPacket& packet, FiringOffsets& out) const;
  // Laser a block's return belongs to (HDL-64E lower blocks carry lasers 32..63).
  static int laser_of(const RawBlock& block, int return_index, Model model);

  // The point laser `laser` returns at azimuth `azimuth_cdeg` for a raw distance (counts, real
  // valued so encoders can invert it), in double precision.
  Point3 point_at(int laser, std::uint16_t azimuth_cdeg, double raw_distance) const;
  // The beam `point_at` evaluates: beam(l, a).at(d) == point_at(l, a, d), bit for bit.
  Beam beam(int laser, std::uint16_t azimuth_cdeg) const;
  double intensity_at(int laser, double raw_distance, std::uint8_t raw_intensity) const;

 private:
  // Table slots: the position of a return in a block (0..31), plus 32 for HDL-64E lower
  // blocks. A VLP-16 block carries its 16 lasers twice (two firing sequences), so its slots
  // 16..31 repeat lasers 0..15 and a whole block is one run of 32 consecutive slots.
  static constexpr int kSlots = 64;
  // Per-slot constants folded from the calibration at construction, one array per term
  // (structure of arrays): a block's returns read consecutive floats of each array, so the
  // per-block loop runs over contiguous lanes and the compiler vectorises it. Terms a laser
  // does not use are neutral (two-point k/c = 0, focal slope 0 with a 0..255 clamp), so every
  // laser runs the same branch-free arithmetic.
  struct LaserTables {
    std::array<float, kSlots> cos_vert, sin_vert, cos_rot, sin_rot;
    std::array<float, kSlots> dist_correction, vert_offset_sin, vert_offset_cos, horiz_offset;
    std::array<float, kSlots> kx, cx, ky, cy;  // two-point terms: corr = k * (|.| - ref) + c
    std::array<float, kSlots> focal_offset, focal_slope, min_intensity, max_intensity;
    // A point's last 4 bytes as one word: ring | laser_id << 24 (return_type << 16 is added
    // per block).
    std::array<std::uint32_t, kSlots> point_tail;
  };
  struct LaneFirings;  // per lane of a run: firing azimuth and time
  // Firing time of lane `lane` of column `c` after the packet timestamp, microseconds.
  double lane_offset_us(const Column& c, int lane) const;
  // Azimuth and time of column `c`'s firings, into lanes [offset, offset + c.return_count).
  void fill_firings(const Column& c, float time_base_s, LaneFirings& lanes, int offset) const;
  // Decodes kLanes returns of a block (lane i = slot first_slot + i), writes the kept points
  // from `dst` on and returns the new end. Compiled per lane count (32: a block; 16: half a
  // VLP-16 block, when a revolution cut splits it) and per correction the calibration uses at
  // all, so a builtin calibration skips the two-point and focal arithmetic; picked once, at
  // construction.
  template <int kLanes, bool kTwoPoint, bool kFocal>
  LidarPoint* decode_block(const RawReturn* returns, int first_slot, const LaneFirings& lanes,
                           std::uint8_t return_type, LidarPoint* dst) const;
  using BlockDecoder = LidarPoint* (VelodyneDecoder::*)(const RawReturn*, int, const LaneFirings&,
                                                        std::uint8_t, LidarPoint*) const;
  template <int kLanes>
  static BlockDecoder block_decoder_for(bool two_point, bool focal);
  BlockDecoder block_decoder_ = nullptr;   // a whole block (or column of 32)
  BlockDecoder column_decoder_ = nullptr;  // one column (the same but for VLP-16)

  Model model_;
  ModelTiming timing_;
  Calibration calibration_;
  DecoderOptions options_;
  int laser_count_ = 0;
  LaserTables lasers_{};
  std::vector<Beam> beams_;           // per laser, the azimuth's terms left at 0 degrees
  bool lanes_fire_together_ = false;  // HDL-64E: a column's lasers share azimuth and time
  // Per lane (return index within a column): its firing's fraction of the block period (the
  // azimuth interpolation factor) and its firing time after the column's first, microseconds.
  std::array<float, kReturnsPerBlock> lane_fraction_{}, lane_dt_us_{};
  float min_range_m_, max_range_m_, resolution_m_;
};

// Azimuth tables shared by every decoder (0.01 degree steps).
const std::array<float, kAzimuthCount>& azimuth_cos_table();
const std::array<float, kAzimuthCount>& azimuth_sin_table();

}  // namespace zeus::lidar
