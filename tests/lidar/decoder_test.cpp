// Decoder geometry, timing, return modes and filters on hand-built packets.
#include "zeus/lidar/decoder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace zeus::lidar {
namespace {

constexpr double kDeg = M_PI / 180.0;

DataPacket vlp16_packet(std::uint16_t first_azimuth, std::uint16_t step, ReturnMode mode) {
  DataPacket p;
  const bool dual = mode == ReturnMode::kDual;
  for (int b = 0; b < kBlocksPerPacket; ++b) {
    const int column = dual ? b / 2 : b;
    p.blocks[b].azimuth = static_cast<std::uint16_t>((first_azimuth + column * step) % 36000);
  }
  p.factory_return = static_cast<std::uint8_t>(mode);
  p.factory_product = 0x22;
  return p;
}

// A 64-laser calibration exercising every correction (values in the sztaki file's ranges).
Calibration synthetic_hdl64() {
  Calibration c;
  c.source = "synthetic";
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int id = 0; id < 64; ++id) {
    LaserCorrection l;
    l.laser_id = id;
    l.rot_correction_rad = u(rng) * 8 * kDeg;
    l.vert_correction_rad = (-24.0 + id * 0.42) * kDeg;
    l.dist_correction_m = 1.4 + 0.1 * u(rng);
    l.two_pt_correction_available = true;
    l.dist_correction_x_m = l.dist_correction_m + 0.05 * u(rng);
    l.dist_correction_y_m = l.dist_correction_m + 0.05 * u(rng);
    l.vert_offset_m = 0.2 + 0.02 * u(rng);
    l.horiz_offset_m = (id % 2 ? -1 : 1) * 0.026;
    l.focal_distance_m = 10.0;
    l.focal_slope = 1.2;
    l.min_intensity = 10;
    l.max_intensity = 230;
    c.lasers.push_back(l);
  }
  return c;
}

TEST(LidarDecoder, Vlp16PointGeometryFollowsTheManual) {
  VelodyneDecoder decoder(Model::kVlp16, builtin_calibration(Model::kVlp16));
  DataPacket p = vlp16_packet(0, 0, ReturnMode::kStrongest);
  p.blocks[0].returns[0] = {5000, 77};  // laser 0: -15 deg, 10 m, azimuth 0
  p.blocks[3].azimuth = 9000;           // 90 deg: the sensor's right
  p.blocks[3].returns[1] = {2500, 12};  // laser 1: +1 deg, 5 m
  std::vector<LidarPoint> points;
  ASSERT_EQ(decoder.decode(p, 0.0f, points), 2u);
  // Each laser sits off the optical centre by its vertical correction (laser 0: +11.2 mm,
  // laser 1: -0.7 mm), perpendicular to its beam.
  EXPECT_NEAR(points[0].x, 10 * std::cos(15 * kDeg) + 0.0112 * std::sin(15 * kDeg), 1e-4);
  EXPECT_NEAR(points[0].y, 0.0, 1e-4);
  EXPECT_NEAR(points[0].z, -10 * std::sin(15 * kDeg) + 0.0112 * std::cos(15 * kDeg), 1e-4);
  EXPECT_EQ(points[0].intensity, 77);
  EXPECT_EQ(points[0].ring, 0);
  EXPECT_EQ(points[0].laser_id, 0);
  // Velodyne azimuth turns clockwise seen from above: 90 deg is -y (right) in x-forward frame.
  EXPECT_NEAR(points[1].x, 0.0, 2e-3);
  EXPECT_NEAR(points[1].y, -5 * std::cos(1 * kDeg), 1e-3);
  EXPECT_NEAR(points[1].z, 5 * std::sin(1 * kDeg) - 0.0007 * std::cos(1 * kDeg), 1e-4);
  EXPECT_EQ(points[1].ring, 8);
}

TEST(LidarDecoder, Vlp16SecondSequenceIsInterpolatedAndTimed) {
  VelodyneDecoder decoder(Model::kVlp16, builtin_calibration(Model::kVlp16));
  DataPacket p = vlp16_packet(1000, 40, ReturnMode::kStrongest);
  p.blocks[1].returns[16 + 3] = {5000, 1};  // block 1, sequence 1, laser 3
  std::vector<LidarPoint> points;
  ASSERT_EQ(decoder.decode(p, 0.5f, points), 1u);
  EXPECT_NEAR(points[0].time_s, 0.5 + (110.592 + 55.296 + 3 * 2.304) * 1e-6, 1e-7);
  EXPECT_NEAR(decoder.firing_offset_us(p, 1, 19), 110.592 + 55.296 + 3 * 2.304, 1e-3);
  FiringAzimuths azimuths;
  decoder.firing_azimuths(p, azimuths);
  // 1040 + 40 * (55.296 + 3 * 2.304) / 110.592 = 1062.5 -> 1062 or 1063.
  EXPECT_NEAR(azimuths[1][19], 1062.5, 0.6);
  EXPECT_EQ(azimuths[1][0], 1040);
  const double azimuth = std::atan2(-points[0].y, points[0].x) / kDeg * 100;
  EXPECT_NEAR(azimuth, azimuths[1][19], 0.6);
}

TEST(LidarDecoder, DualReturnBlocksCarryLastThenStrongest) {
  DataPacket p = vlp16_packet(0, 40, ReturnMode::kDual);
  p.blocks[0].returns[0] = {6000, 10};  // last
  p.blocks[1].returns[0] = {5000, 90};  // strongest
  for (const auto& [filter, expected] :
       {std::pair{ReturnFilter::kAll, 2u}, std::pair{ReturnFilter::kStrongest, 1u},
        std::pair{ReturnFilter::kLast, 1u}}) {
    DecoderOptions options;
    options.returns = filter;
    VelodyneDecoder decoder(Model::kVlp16, builtin_calibration(Model::kVlp16), options);
    EXPECT_EQ(decoder.return_mode(p), ReturnMode::kDual);
    std::vector<LidarPoint> points;
    ASSERT_EQ(decoder.decode(p, 0.0f, points), expected);
    if (filter == ReturnFilter::kStrongest) {
      EXPECT_EQ(points[0].intensity, 90);
    }
    if (filter == ReturnFilter::kLast) {
      EXPECT_EQ(points[0].intensity, 10);
    }
    if (filter == ReturnFilter::kAll) {
      EXPECT_EQ(points[0].return_type, static_cast<std::uint8_t>(ReturnType::kLast));
      EXPECT_EQ(points[1].return_type, static_cast<std::uint8_t>(ReturnType::kStrongest));
      EXPECT_EQ(points[0].time_s, points[1].time_s);  // one firing, two echoes
    }
  }
}

TEST(LidarDecoder, RangeLimitsDropNearAndFarReturns) {
  DecoderOptions options;
  options.min_range_m = 1.0;
  options.max_range_m = 50.0;
  VelodyneDecoder decoder(Model::kVlp16, builtin_calibration(Model::kVlp16), options);
  DataPacket p = vlp16_packet(0, 40, ReturnMode::kStrongest);
  p.blocks[0].returns[0] = {400, 1};    // 0.8 m
  p.blocks[0].returns[1] = {30000, 1};  // 60 m
  p.blocks[0].returns[2] = {10000, 1};  // 20 m
  std::vector<LidarPoint> points;
  EXPECT_EQ(decoder.decode(p, 0.0f, points), 1u);
}

TEST(LidarDecoder, FastPathMatchesDoublePrecisionGeometryWithEveryCorrection) {
  VelodyneDecoder decoder(Model::kHdl64eS2, synthetic_hdl64());
  std::mt19937 rng(5);
  DataPacket p;
  for (int b = 0; b < kBlocksPerPacket; ++b) {
    p.blocks[b].flag = b % 2 ? kLowerBlockFlag : kUpperBlockFlag;
    p.blocks[b].azimuth = static_cast<std::uint16_t>((b / 2) * 2000 + 17);
    for (RawReturn& r : p.blocks[b].returns)
      r = {static_cast<std::uint16_t>(500 + rng() % 50000), static_cast<std::uint8_t>(rng())};
  }
  std::vector<LidarPoint> points;
  ASSERT_EQ(decoder.decode(p, 0.0f, points), 384u);
  std::size_t i = 0;
  for (int b = 0; b < kBlocksPerPacket; ++b)
    for (int r = 0; r < kReturnsPerBlock; ++r, ++i) {
      const int laser = VelodyneDecoder::laser_of(p.blocks[b], r, Model::kHdl64eS2);
      ASSERT_EQ(points[i].laser_id, laser);
      const Point3 exact =
          decoder.point_at(laser, p.blocks[b].azimuth, p.blocks[b].returns[r].distance);
      EXPECT_NEAR(points[i].x, exact.x, 5e-4);
      EXPECT_NEAR(points[i].y, exact.y, 5e-4);
      EXPECT_NEAR(points[i].z, exact.z, 5e-4);
      const double intensity = decoder.intensity_at(laser, p.blocks[b].returns[r].distance,
                                                    p.blocks[b].returns[r].intensity);
      EXPECT_NEAR(points[i].intensity, intensity, 1e-3);
      EXPECT_GE(points[i].intensity, 10);
      EXPECT_LE(points[i].intensity, 230);
    }
  // Upper and lower blocks of a column fire together; columns 48 us apart.
  EXPECT_EQ(points[0].time_s, points[32].time_s);
  EXPECT_NEAR(points[64].time_s - points[0].time_s, 1e6 / (3472.0 * 6.0) * 1e-6, 1e-8);
}

double off_chord_m(const Beam& beam, double raw_a, double raw_b, double raw) {
  const Point3 a = beam.at(raw_a), b = beam.at(raw_b), p = beam.at(raw);
  const double dx = b.x - a.x, dy = b.y - a.y, dz = b.z - a.z;
  const double s =
      ((p.x - a.x) * dx + (p.y - a.y) * dy + (p.z - a.z) * dz) / (dx * dx + dy * dy + dz * dz);
  return std::hypot(p.x - a.x - s * dx, p.y - a.y - s * dy, p.z - a.z - s * dz);
}

// A beam is point_at's, and straight_between says where the two-point correction leaves it one
// line: there every point lies on the chord; where it does not, the beam bends off it.
TEST(LidarDecoder, BeamIsPointAtAndStraightWhereNoTwoPointTermChangesSign) {
  VelodyneDecoder decoder(Model::kHdl64eS2, synthetic_hdl64());
  int straight = 0, bent = 0;
  for (int laser = 0; laser < 64; laser += 3)
    for (int azimuth = 0; azimuth < 36000; azimuth += 7) {
      const auto az = static_cast<std::uint16_t>(azimuth);
      const Beam beam = decoder.beam(laser, az);
      for (const double raw : {600.0, 12345.0, 60000.0}) {
        const Point3 p = beam.at(raw), q = decoder.point_at(laser, az, raw);
        ASSERT_EQ(p.x, q.x);
        ASSERT_EQ(p.y, q.y);
        ASSERT_EQ(p.z, q.z);
      }
      double worst = 0;
      for (double raw = 1100; raw < 59000; raw += 997)
        worst = std::max(worst, off_chord_m(beam, 1000, 59000, raw));
      if (beam.straight_between(1000, 59000)) {
        ++straight;
        ASSERT_LT(worst, 1e-9) << "laser " << laser << " azimuth " << azimuth;
      } else if (worst > 1e-7) {  // far above rounding; kinks bend by up to ~25 um
        ++bent;
      }
    }
  EXPECT_GT(straight, 20 * 4000);
  EXPECT_GT(bent, 20);
  const Beam vlp = VelodyneDecoder(Model::kVlp16, builtin_calibration(Model::kVlp16)).beam(3, 0);
  EXPECT_TRUE(vlp.straight_between(0, 65535));
}

TEST(LidarDecoder, FiringOffsetsOfAPacketAreEachReturnsOffset) {
  for (const Model model : {Model::kVlp16, Model::kHdl64eS2}) {
    const bool hdl64 = model == Model::kHdl64eS2;
    VelodyneDecoder decoder(model, hdl64 ? synthetic_hdl64() : builtin_calibration(model));
    DataPacket p = vlp16_packet(100, 20, ReturnMode::kStrongest);
    if (hdl64)
      for (int b = 0; b < kBlocksPerPacket; ++b) {
        p.blocks[b].flag = b % 2 ? kLowerBlockFlag : kUpperBlockFlag;
        p.blocks[b].azimuth = static_cast<std::uint16_t>(100 + (b / 2) * 20);
      }
    FiringOffsets offsets;
    decoder.firing_offsets_us(p, offsets);
    for (int b = 0; b < kBlocksPerPacket; ++b)
      for (int r = 0; r < kReturnsPerBlock; ++r)
        ASSERT_EQ(offsets[b][r], decoder.firing_offset_us(p, b, r))
            << to_string(model) << " block " << b << " return " << r;
    EXPECT_GT(offsets[kBlocksPerPacket - 1][kReturnsPerBlock - 1], 0.0);
  }
}

TEST(LidarDecoder, TooSmallCalibrationIsRefused) {
  EXPECT_THROW(VelodyneDecoder(Model::kHdl64eS2, builtin_calibration(Model::kHdl32e)),
               CalibrationError);
}

// The manual's interpolation in double precision: a firing's azimuth is its block's plus the
// block's azimuth step times the firing's time in the block over the block period, rounded once
// to the 0.01 degree the tables hold.
TEST(LidarDecoder, FiringAzimuthsAreTheManualsInterpolationRoundedOnce) {
  for (const Model model : {Model::kVlp16, Model::kHdl32e}) {
    VelodyneDecoder decoder(model, builtin_calibration(model));
    const ModelTiming t = timing(model);
    for (const int step_cdeg : {19, 20, 21, 33, 39, 40, 41, 79}) {
      const auto step = static_cast<std::uint16_t>(step_cdeg);
      SCOPED_TRACE(std::string(to_string(model)) + " step " + std::to_string(step));
      DataPacket p = vlp16_packet(35950, step, ReturnMode::kStrongest);
      if (model == Model::kHdl32e) p.factory_product = 0x21;
      FiringAzimuths azimuths;
      decoder.firing_azimuths(p, azimuths);
      int mismatches = 0;
      for (int b = 0; b < kBlocksPerPacket; ++b)
        for (int r = 0; r < kReturnsPerBlock; ++r) {
          const double in_block_us = decoder.firing_offset_us(p, b, r) - b * t.block_period_us;
          const double exact = p.blocks[b].azimuth + step * in_block_us / t.block_period_us;
          const double frac = exact - std::floor(exact);
          if (std::fabs(frac - 0.5) < 1e-4) continue;  // a tie: either neighbour is right
          const auto expected = static_cast<std::uint16_t>(std::lround(exact) % 36000);
          if (azimuths[b][r] != expected) {
            if (++mismatches <= 3)
              ADD_FAILURE() << "block " << b << " return " << r << ": " << azimuths[b][r]
                            << ", manual " << exact;
          }
        }
      EXPECT_EQ(mismatches, 0);
    }
  }
}

TEST(LidarDecoder, BuiltinVlp16CarriesTheManualsVerticalOffsets) {
  const Calibration c = builtin_calibration(Model::kVlp16);
  ASSERT_EQ(c.lasers.size(), 16u);
  // The VLP-16 manual's table: the lowest beam sits 11.2 mm above the origin, the highest
  // 11.2 mm below, each laser's offset opposite to its elevation.
  const double mm[16] = {11.2, -0.7, 9.7, -2.2, 8.1, -3.7, 6.6, -5.1,
                         5.1,  -6.6, 3.7, -8.1, 2.2, -9.7, 0.7, -11.2};
  for (int id = 0; id < 16; ++id) EXPECT_NEAR(c.lasers[id].vert_offset_m, mm[id] * 1e-3, 1e-9);
  VelodyneDecoder decoder(Model::kVlp16, c);
  DataPacket p = vlp16_packet(0, 0, ReturnMode::kStrongest);
  p.blocks[0].returns[0] = {5000, 1};  // laser 0: -15 deg, 10 m
  std::vector<LidarPoint> points;
  ASSERT_EQ(decoder.decode(p, 0.0f, points), 1u);
  EXPECT_NEAR(points[0].z, -10 * std::sin(15 * kDeg) + 0.0112 * std::cos(15 * kDeg), 1e-4);
}

}  // namespace
}  // namespace zeus::lidar
