// Data/position packet codec: round trip, and every malformed input rejected with its place.
#include "zeus/lidar/packet.hpp"

#include <gtest/gtest.h>

#include <random>

namespace zeus::lidar {
namespace {

DataPacket random_packet(std::mt19937& rng) {
  DataPacket p;
  for (int b = 0; b < kBlocksPerPacket; ++b) {
    p.blocks[b].flag = (b % 2) ? kLowerBlockFlag : kUpperBlockFlag;
    p.blocks[b].azimuth = static_cast<std::uint16_t>(rng() % kAzimuthCount);
    for (RawReturn& r : p.blocks[b].returns) {
      r.distance = static_cast<std::uint16_t>(rng());
      r.intensity = static_cast<std::uint8_t>(rng());
    }
  }
  p.timestamp_us = static_cast<std::uint32_t>(rng() % kMicrosecondsPerHour);
  p.factory_return = 0x39;
  p.factory_product = 0x22;
  return p;
}

TEST(LidarPacket, DataPacketRoundTrips) {
  std::mt19937 rng(7);
  for (int i = 0; i < 50; ++i) {
    const DataPacket in = random_packet(rng);
    std::array<std::uint8_t, kDataPacketBytes> bytes{};
    encode_data_packet(in, bytes);
    DataPacket out;
    ASSERT_FALSE(decode_data_packet(bytes, out));
    EXPECT_EQ(out.timestamp_us, in.timestamp_us);
    EXPECT_EQ(out.factory_return, in.factory_return);
    EXPECT_EQ(out.factory_product, in.factory_product);
    for (int b = 0; b < kBlocksPerPacket; ++b) {
      EXPECT_EQ(out.blocks[b].flag, in.blocks[b].flag);
      EXPECT_EQ(out.blocks[b].azimuth, in.blocks[b].azimuth);
      for (int r = 0; r < kReturnsPerBlock; ++r) {
        EXPECT_EQ(out.blocks[b].returns[r].distance, in.blocks[b].returns[r].distance);
        EXPECT_EQ(out.blocks[b].returns[r].intensity, in.blocks[b].returns[r].intensity);
      }
    }
  }
}

TEST(LidarPacket, WireLayoutMatchesTheManual) {
  DataPacket p;
  p.blocks[0].azimuth = 0x1234;
  p.blocks[0].returns[0] = {0xABCD, 0x42};
  p.timestamp_us = 0x01020304;
  p.factory_return = 0x37;
  p.factory_product = 0x22;
  std::array<std::uint8_t, kDataPacketBytes> b{};
  encode_data_packet(p, b);
  EXPECT_EQ(b[0], 0xFF);
  EXPECT_EQ(b[1], 0xEE);
  EXPECT_EQ(b[2], 0x34);
  EXPECT_EQ(b[3], 0x12);
  EXPECT_EQ(b[4], 0xCD);
  EXPECT_EQ(b[5], 0xAB);
  EXPECT_EQ(b[6], 0x42);
  EXPECT_EQ(b[100], 0xFF);  // next block
  EXPECT_EQ(b[1200], 0x04);
  EXPECT_EQ(b[1203], 0x01);
  EXPECT_EQ(b[1204], 0x37);
  EXPECT_EQ(b[1205], 0x22);
}

TEST(LidarPacket, MalformedDataPacketsAreRejectedWithTheirPlace) {
  std::mt19937 rng(3);
  DataPacket good = random_packet(rng);
  std::array<std::uint8_t, kDataPacketBytes> bytes{};
  encode_data_packet(good, bytes);
  DataPacket out;
  auto error = decode_data_packet(std::span(bytes).first(1205), out);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->kind, PacketErrorKind::kShort);
  EXPECT_EQ(error->describe(), "packet too short: 1205 bytes");
  std::vector<std::uint8_t> longer(bytes.begin(), bytes.end());
  longer.push_back(0);
  error = decode_data_packet(longer, out);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->kind, PacketErrorKind::kLong);
  EXPECT_TRUE(decode_data_packet({}, out));

  auto flag = bytes;
  flag[300] = 0x00;  // block 3 flag
  error = decode_data_packet(flag, out);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->kind, PacketErrorKind::kBadBlockFlag);
  EXPECT_EQ(error->offset, 300u);
  EXPECT_NE(error->describe().find("byte 300"), std::string::npos) << error->describe();

  auto azimuth = bytes;
  azimuth[502] = 0xFF;  // block 5 azimuth 0xFFxx
  azimuth[503] = 0xFF;
  error = decode_data_packet(azimuth, out);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->kind, PacketErrorKind::kBadAzimuth);
  EXPECT_EQ(error->value, 65535u);
  EXPECT_EQ(error->offset, 502u);

  auto stamp = bytes;
  stamp[1203] = 0xFF;
  error = decode_data_packet(stamp, out);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->kind, PacketErrorKind::kBadTimestamp);
}

TEST(LidarPacket, PositionPacketRoundTripsWithItsGprmc) {
  PositionPacket in;
  in.timestamp_us = 1'234'567'890;
  in.pps = PpsStatus::kLocked;
  in.nmea = format_rmc(1355263363LL * 1'000'000'000, 37.143, -121.663, 14.8, 158.3);
  std::array<std::uint8_t, kPositionPacketBytes> bytes{};
  encode_position_packet(in, bytes);
  PositionPacket out;
  ASSERT_FALSE(decode_position_packet(bytes, out));
  EXPECT_EQ(out.timestamp_us, in.timestamp_us);
  EXPECT_EQ(out.pps, PpsStatus::kLocked);
  EXPECT_EQ(out.nmea, in.nmea);
  const auto rmc = parse_rmc_time(out.nmea);
  ASSERT_TRUE(rmc);
  EXPECT_TRUE(rmc->valid);
  EXPECT_EQ(rmc->utc_ns, 1355263363LL * 1'000'000'000);
  EXPECT_TRUE(decode_position_packet(std::span(bytes).first(100), out));
}

TEST(LidarPacket, RmcTimeFromARealSensorSentence) {
  // From the HDL-32E capture's position packets.
  const std::string sentence =
      "$GPRMC,220243,A,3708.5809,N,12139.7813,W,028.8,158.3,111212,013.8,E,D*03";
  const auto rmc = parse_rmc_time(sentence);
  ASSERT_TRUE(rmc);
  EXPECT_EQ(rmc->utc_ns, 1355263363LL * 1'000'000'000);
  std::string error;
  std::string bad = sentence;
  bad[10] = '9';
  EXPECT_FALSE(parse_rmc_time(bad, &error));
  EXPECT_EQ(error, "RMC checksum mismatch");
  EXPECT_FALSE(parse_rmc_time("$GPGGA,1*00", &error));
  EXPECT_FALSE(parse_rmc_time("$GPRMC,22,A*33", &error));
  EXPECT_FALSE(parse_rmc_time("", &error));
}

}  // namespace
}  // namespace zeus::lidar
