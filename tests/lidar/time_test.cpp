// Time joining (sensor us-past-hour with GNSS UTC) and model detection.
#include <gtest/gtest.h>

#include "zeus/lidar/model_detector.hpp"
#include "zeus/lidar/time_join.hpp"

namespace zeus::lidar {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;
constexpr std::int64_t kHour = 3600 * kSecond;
// 2026-12-13 10:00:00 UTC.
constexpr std::int64_t kTenOClock = 1797156000LL * kSecond;

TEST(LidarTime, WrappedDeltaCrossesTheHour) {
  EXPECT_EQ(wrapped_delta_us(10, 3'599'999'990u), 20);
  EXPECT_EQ(wrapped_delta_us(3'599'999'990u, 10), -20);
  EXPECT_EQ(wrapped_delta_us(5'000'000, 1'000'000), 4'000'000);
}

TEST(LidarTime, PpsLockedTakesOnlyTheHourFromGnss) {
  TimeJoiner joiner;
  // GNSS says 10:00:00.2; the sensor, still in the previous hour, reads 59:59.9.
  joiner.set_gnss_reference(3'599'900'000u, kTenOClock + 200'000'000, true);
  EXPECT_EQ(joiner.source(), TimeSource::kGnssPps);
  EXPECT_EQ(joiner.to_utc_ns(3'599'900'000u, 0), kTenOClock - 100'000'000);
  EXPECT_EQ(joiner.to_utc_ns(50'000u, 0), kTenOClock + 50'000'000);  // after the wrap
  // And the other way: GNSS still 09:59:59.9, the sensor already wrapped to 00:00.1.
  TimeJoiner other;
  other.set_gnss_reference(100'000u, kTenOClock - 100'000'000, true);
  EXPECT_EQ(other.to_utc_ns(100'000u, 0), kTenOClock + 100'000'000);
}

TEST(LidarTime, ChainedReferenceSurvivesLongGaps) {
  TimeJoiner joiner;
  joiner.set_gnss_reference(0, kTenOClock, true);
  // Packets every 20 minutes: each step is under half an hour, so the hour never aliases.
  std::int64_t expected = kTenOClock;
  std::uint32_t us = 0;
  for (int i = 0; i < 9; ++i) {
    us = static_cast<std::uint32_t>((us + 1'200'000'000u) % 3'600'000'000u);
    expected += 20 * 60 * kSecond;
    EXPECT_EQ(joiner.to_utc_ns(us, 0), expected);
  }
}

TEST(LidarTime, WithoutPpsTheGprmcSecondAnchorsOnceAndHolds) {
  TimeJoiner joiner;
  PositionPacket packet;
  packet.timestamp_us = 1'000'000'000u;  // sensor clock unrelated to UTC minutes
  packet.pps = PpsStatus::kAbsent;
  packet.nmea = format_rmc(kTenOClock + 5 * kSecond, 43.66, -79.39, 0, 0);
  std::string error;
  ASSERT_TRUE(joiner.on_position_packet(packet, &error)) << error;
  EXPECT_EQ(joiner.source(), TimeSource::kGnss);
  EXPECT_EQ(joiner.to_utc_ns(1'000'500'000u, 0), kTenOClock + 5 * kSecond + 500'000'000);
  // A second later the receiver reports the next second; the mapping (within it) is kept.
  packet.timestamp_us = 1'001'300'000u;
  packet.nmea = format_rmc(kTenOClock + 6 * kSecond, 43.66, -79.39, 0, 0);
  ASSERT_TRUE(joiner.on_position_packet(packet, &error));
  EXPECT_EQ(joiner.to_utc_ns(1'001'300'000u, 0), kTenOClock + 6 * kSecond + 300'000'000);
  // No fix: rejected with a reason, mapping unchanged.
  packet.nmea = "$GPRMC,100006,V,,,,,,,131226,,,N*";
  EXPECT_FALSE(joiner.on_position_packet(packet, &error));
  packet.nmea.clear();
  EXPECT_FALSE(joiner.on_position_packet(packet, &error));
  EXPECT_EQ(error, "position packet carries no NMEA sentence");
}

TEST(LidarTime, HostFallbackFollowsTheSensorClockAndReanchorsOnDrift) {
  TimeJoiner joiner;
  EXPECT_EQ(joiner.to_utc_ns(1000, kTenOClock), kTenOClock);
  // Host jitter does not leak into the stamps: the sensor clock rules.
  EXPECT_EQ(joiner.to_utc_ns(2000, kTenOClock + 3'000'000), kTenOClock + 1'000'000);
  EXPECT_EQ(joiner.source(), TimeSource::kHost);
  // More than half a second of disagreement (sensor reset): re-anchor.
  EXPECT_EQ(joiner.to_utc_ns(5, kTenOClock + kHour / 100), kTenOClock + kHour / 100);
}

DataPacket packet_with(std::uint8_t product, std::uint32_t timestamp_us) {
  DataPacket p;
  p.factory_product = product;
  p.factory_return = 0x37;
  p.timestamp_us = timestamp_us;
  return p;
}

TEST(LidarModelDetector, ProductIdsAndLowerBlocks) {
  EXPECT_EQ(ModelDetector().observe(packet_with(0x22, 0)), Model::kVlp16);
  EXPECT_EQ(ModelDetector().observe(packet_with(0x24, 0)), Model::kVlp16);
  EXPECT_EQ(ModelDetector().observe(packet_with(0x28, 0)), Model::kVlp32c);
  DataPacket hdl64 = packet_with(0x00, 0);
  hdl64.blocks[1].flag = kLowerBlockFlag;
  EXPECT_EQ(ModelDetector().observe(hdl64), Model::kHdl64eS2);
  ModelDetector unknown;
  EXPECT_FALSE(unknown.observe(packet_with(0x99, 0)));
  EXPECT_EQ(unknown.problem(), "unknown product id 0x99 in factory byte 1205");
}

TEST(LidarModelDetector, Product0x21IsResolvedByPacketSpacing) {
  ModelDetector hdl32;
  EXPECT_FALSE(hdl32.observe(packet_with(0x21, 1000)));
  EXPECT_TRUE(hdl32.problem().empty());
  EXPECT_EQ(hdl32.observe(packet_with(0x21, 1553)), Model::kHdl32e);
  ModelDetector vlp16;
  EXPECT_FALSE(vlp16.observe(packet_with(0x21, 3'599'999'000u)));
  EXPECT_EQ(vlp16.observe(packet_with(0x21, 327)), Model::kVlp16);  // across the hour
  ModelDetector gap;
  EXPECT_FALSE(gap.observe(packet_with(0x21, 0)));
  EXPECT_FALSE(gap.observe(packet_with(0x21, 900)));
  EXPECT_NE(gap.problem().find("matches neither"), std::string::npos);
}

}  // namespace
}  // namespace zeus::lidar
