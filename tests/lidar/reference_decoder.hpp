// The per-point scalar Velodyne decoder as it was before the lane-batched rewrite: one point at
// a time, per-laser structs, a branch per correction. Kept only in tests and the benchmark, as
// the reference the fast decoder must reproduce and the baseline its speed is measured against.
#pragma once

#include <cstddef>
#include <vector>

#include "zeus/lidar/decoder.hpp"

namespace zeus::lidar::reference {

class ScalarDecoder {
 public:
  ScalarDecoder(Model model, const Calibration& calibration, DecoderOptions options = {});
  // Same contract as VelodyneDecoder::decode: appends the kept points of every column.
  std::size_t decode(const DataPacket& packet, float time_base_s,
                     std::vector<LidarPoint>& out) const;

 private:
  struct LaserTable {
    float cos_vert, sin_vert, cos_rot, sin_rot;
    float dist_correction, vert_offset_sin, vert_offset_cos, horiz_offset;
    bool two_pt;
    float kx, cx, ky, cy;
    bool focal;
    float focal_offset, focal_slope;
    float min_intensity, max_intensity;
    std::uint16_t ring;
  };
  VelodyneDecoder columns_;  // column layout and return mode only
  ModelTiming timing_;
  DecoderOptions options_;
  std::vector<LaserTable> lasers_;
  float min_range_m_, max_range_m_, resolution_m_;
};

}  // namespace zeus::lidar::reference
