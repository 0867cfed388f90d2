// The lane-batched decoder against the per-point scalar reference it replaced: random packets of
// every model and return mode, through calibrations where some lasers use the two-point and
// focal corrections and some do not (the fast path runs neutral terms instead of branches).
#include <gtest/gtest.h>

#include <random>

#include "reference_decoder.hpp"
#include "zeus/lidar/decoder.hpp"

namespace zeus::lidar {
namespace {

constexpr double kDeg = M_PI / 180.0;

Calibration mixed_calibration(int lasers) {
  Calibration c;
  c.source = "mixed";
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int id = 0; id < lasers; ++id) {
    LaserCorrection l;
    l.laser_id = id;
    l.rot_correction_rad = u(rng) * 8 * kDeg;
    l.vert_correction_rad = (-24.0 + id * 30.0 / lasers) * kDeg;
    l.dist_correction_m = 1.4 + 0.1 * u(rng);
    l.two_pt_correction_available = id % 3 != 0;
    l.dist_correction_x_m = l.dist_correction_m + 0.05 * u(rng);
    l.dist_correction_y_m = l.dist_correction_m + 0.05 * u(rng);
    l.vert_offset_m = 0.2 + 0.02 * u(rng);
    l.horiz_offset_m = (id % 2 ? -1 : 1) * 0.026;
    if (id % 4 != 1) {
      l.focal_distance_m = 10.0 + u(rng);
      l.focal_slope = 1.2 + u(rng);
      l.min_intensity = 10;
      l.max_intensity = 230;
    } else {
      l.min_intensity = 40;  // ignored without a focal correction, as in the reference
      l.max_intensity = 90;
    }
    c.lasers.push_back(l);
  }
  return c;
}

DataPacket random_packet(Model model, ReturnMode mode, std::mt19937& rng) {
  DataPacket p;
  const bool paired = is_hdl64(model) || mode == ReturnMode::kDual;
  int azimuth = static_cast<int>(rng() % 36000);
  const int step = 10 + static_cast<int>(rng() % 30);
  for (int b = 0; b < kBlocksPerPacket; ++b) {
    if (b > 0 && (!paired || b % 2 == 0)) azimuth = (azimuth + step) % 36000;  // wraps past 0
    p.blocks[b].azimuth = static_cast<std::uint16_t>(azimuth);
    p.blocks[b].flag = is_hdl64(model) && b % 2 ? kLowerBlockFlag : kUpperBlockFlag;
    for (RawReturn& r : p.blocks[b].returns) {
      // No return, below the minimum range, ordinary, beyond the maximum range.
      const std::uint32_t kind = rng() % 8;
      r.distance = kind == 0   ? 0
                   : kind == 1 ? static_cast<std::uint16_t>(rng() % 200)
                               : static_cast<std::uint16_t>(rng() % 65536);
      r.intensity = static_cast<std::uint8_t>(rng());
    }
  }
  p.timestamp_us = static_cast<std::uint32_t>(rng() % kMicrosecondsPerHour);
  p.factory_return = static_cast<std::uint8_t>(mode);
  p.factory_product = model == Model::kVlp32c ? 0x28 : model == Model::kHdl32e ? 0x21 : 0x22;
  return p;
}

void expect_same(const std::vector<LidarPoint>& fast, const std::vector<LidarPoint>& reference) {
  ASSERT_EQ(fast.size(), reference.size());
  for (std::size_t i = 0; i < fast.size(); ++i) {
    const LidarPoint &a = fast[i], &b = reference[i];
    ASSERT_EQ(a.laser_id, b.laser_id) << "point " << i;
    ASSERT_EQ(a.ring, b.ring) << "point " << i;
    ASSERT_EQ(a.return_type, b.return_type) << "point " << i;
    // Same float arithmetic in the same order; the margin only allows for a compiler that
    // contracts multiply-adds differently in the two.
    ASSERT_NEAR(a.x, b.x, 1e-5) << "point " << i;
    ASSERT_NEAR(a.y, b.y, 1e-5) << "point " << i;
    ASSERT_NEAR(a.z, b.z, 1e-5) << "point " << i;
    ASSERT_NEAR(a.intensity, b.intensity, 1e-4) << "point " << i;
    ASSERT_EQ(a.time_s, b.time_s) << "point " << i;
  }
}

TEST(LidarDecoderReference, LaneDecoderMatchesTheScalarReferenceForEveryModelAndMode) {
  std::mt19937 rng(2024);
  for (const Model model :
       {Model::kVlp16, Model::kVlp32c, Model::kHdl32e, Model::kHdl64eS2, Model::kHdl64eS3}) {
    const Calibration calibration = mixed_calibration(timing(model).lasers);
    for (const ReturnMode mode : {ReturnMode::kStrongest, ReturnMode::kLast, ReturnMode::kDual}) {
      if (is_hdl64(model) && mode != ReturnMode::kStrongest) continue;  // not in the packets
      for (const ReturnFilter filter :
           {ReturnFilter::kAll, ReturnFilter::kStrongest, ReturnFilter::kLast}) {
        DecoderOptions options;
        options.returns = filter;
        options.max_range_m = 90.0;
        const VelodyneDecoder fast(model, calibration, options);
        const reference::ScalarDecoder slow(model, calibration, options);
        for (int n = 0; n < 50; ++n) {
          SCOPED_TRACE(std::string(to_string(model)) + " " + std::string(to_string(mode)) +
                       " packet " + std::to_string(n));
          const DataPacket packet = random_packet(model, mode, rng);
          std::vector<LidarPoint> a, b;
          const float base = static_cast<float>(n) * 1e-3f;
          EXPECT_EQ(fast.decode(packet, base, a), slow.decode(packet, base, b));
          ASSERT_NO_FATAL_FAILURE(expect_same(a, b));
          ASSERT_FALSE(a.empty());
        }
      }
    }
  }
}

TEST(LidarDecoderReference, BuiltinCalibrationsMatchTheReference) {
  std::mt19937 rng(99);
  for (const Model model : {Model::kVlp16, Model::kHdl32e}) {
    const VelodyneDecoder fast(model, builtin_calibration(model));
    const reference::ScalarDecoder slow(model, builtin_calibration(model));
    for (int n = 0; n < 50; ++n) {
      const DataPacket packet = random_packet(model, ReturnMode::kStrongest, rng);
      std::vector<LidarPoint> a, b;
      fast.decode(packet, 0.0f, a);
      slow.decode(packet, 0.0f, b);
      ASSERT_NO_FATAL_FAILURE(expect_same(a, b));
    }
  }
}

// Revolution cuts decode a packet in two column ranges; the split halves must give exactly the
// whole packet's points (a VLP-16 block is decoded whole when both its columns are in range,
// half by half otherwise).
TEST(LidarDecoderReference, ColumnRangesSplitAnywhereGiveTheWholePacket) {
  std::mt19937 rng(31);
  for (const Model model : {Model::kVlp16, Model::kVlp32c, Model::kHdl32e, Model::kHdl64eS2}) {
    const VelodyneDecoder decoder(model, mixed_calibration(timing(model).lasers));
    for (int n = 0; n < 20; ++n) {
      const DataPacket packet = random_packet(model, ReturnMode::kStrongest, rng);
      VelodyneDecoder::Columns cols;
      const int count = decoder.columns(packet, cols);
      std::vector<LidarPoint> whole;
      decoder.decode_columns(packet, cols, 0, count, 0.25f, whole);
      for (int split = 0; split <= count; ++split) {
        SCOPED_TRACE(std::string(to_string(model)) + " split at column " + std::to_string(split));
        std::vector<LidarPoint> halves;
        const std::size_t head = decoder.decode_columns(packet, cols, 0, split, 0.25f, halves);
        const std::size_t tail = decoder.decode_columns(packet, cols, split, count, 0.25f, halves);
        EXPECT_EQ(head + tail, whole.size());
        ASSERT_NO_FATAL_FAILURE(expect_same(halves, whole));
      }
    }
  }
}

}  // namespace
}  // namespace zeus::lidar
