// The scanner on simulated packets: revolutions cut at the configured azimuth, losses
// inferred from azimuth gaps, malformed packets counted without losing accepted data.
#include "zeus/lidar/scanner.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "zeus/sim_lidar/velodyne_simulator.hpp"

namespace zeus::lidar {
namespace {

constexpr std::int64_t kStart = 1797156000LL * 1'000'000'000;

struct Feed {
  sim_lidar::VelodyneSimulator sim;
  double period_ns;
  explicit Feed(Model model = Model::kVlp16, ReturnMode mode = ReturnMode::kStrongest)
      : sim([&] {
          sim_lidar::SimulatorConfig c;
          c.model = model;
          c.calibration = builtin_calibration(model);
          c.return_mode = mode;
          c.start_utc_ns = kStart;
          c.start_azimuth_deg = 100.0;
          return c;
        }()),
        period_ns(1e9 / sim.packets_per_second()) {}
  std::array<std::uint8_t, kDataPacketBytes> packet(int n) {
    std::array<std::uint8_t, kDataPacketBytes> bytes{};
    sim.data_packet(time(n), bytes);
    return bytes;
  }
  std::int64_t time(int n) const { return kStart + static_cast<std::int64_t>(n * period_ns); }
};

double azimuth_deg(const LidarPoint& p) {
  double a = std::atan2(-p.y, p.x) * 180.0 / M_PI;
  return a < 0 ? a + 360.0 : a;
}

TEST(LidarScanner, CutsWholeRevolutionsAtTheConfiguredAzimuth) {
  Feed feed;
  ScannerConfig config;
  config.cut_azimuth_deg = 180.0;
  std::vector<PointCloud> clouds;
  LidarScanner scanner(config, [&](PointCloud&& c) { clouds.push_back(std::move(c)); });
  const int packets = static_cast<int>(feed.sim.packets_per_second() * 0.35);  // 3.5 turns
  for (int n = 0; n < packets; ++n) scanner.on_data_packet(feed.packet(n), feed.time(n));
  ASSERT_EQ(clouds.size(), 3u);  // part turn before the first cut is not emitted
  EXPECT_EQ(scanner.model(), Model::kVlp16);
  EXPECT_EQ(scanner.stats().rejected, 0u);
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    const PointCloud& c = clouds[i];
    EXPECT_EQ(c.sequence, i);
    EXPECT_NEAR(c.packets, 754 / 10, 2);
    EXPECT_EQ(c.lost_packets, 0u);
    EXPECT_EQ(c.rings, 16);
    ASSERT_GT(c.points.size(), 5000u);
    // Starts just after 180 deg (laser azimuths are the firing azimuth here: no rot correction).
    EXPECT_NEAR(azimuth_deg(c.points.front()), 180.0, 0.5);
    EXPECT_NEAR(azimuth_deg(c.points.back()), 180.0, 0.5);
    EXPECT_FLOAT_EQ(c.points.front().time_s, 0.0f);
    float previous = 0;
    for (const LidarPoint& p : c.points) {
      ASSERT_GE(p.time_s, previous);
      previous = p.time_s;
    }
    EXPECT_NEAR(previous, 0.1, 0.002);
    if (i > 0) {
      EXPECT_NEAR(static_cast<double>(c.stamp_ns - clouds[i - 1].stamp_ns), 1e8, 2e5);
    }
  }
  // First cut: 180 deg is reached 80 deg after the 100 deg start at 3600 deg/s.
  EXPECT_NEAR(static_cast<double>(clouds[0].stamp_ns - kStart), 80.0 / 3600.0 * 1e9, 2e5);
  scanner.flush();
  EXPECT_EQ(clouds.size(), 4u);  // the half turn in progress
}

TEST(LidarScanner, LostPacketsAreInferredFromAzimuthGaps) {
  Feed feed;
  ScannerConfig config;
  config.cut_azimuth_deg = 0.0;
  std::vector<PointCloud> clouds;
  LidarScanner scanner(config, [&](PointCloud&& c) { clouds.push_back(std::move(c)); });
  for (int n = 0; n < 250; ++n) {
    if (n == 100 || n == 101 || n == 102 || n == 180) continue;  // the network ate these
    scanner.on_data_packet(feed.packet(n), feed.time(n));
  }
  EXPECT_EQ(scanner.stats().lost_packets, 4u);
  std::uint32_t in_clouds = 0;
  for (const PointCloud& c : clouds) in_clouds += c.lost_packets;
  EXPECT_EQ(in_clouds, 4u);
}

TEST(LidarScanner, MalformedPacketsAreCountedAndAcceptedDataKept) {
  Feed feed;
  ScannerConfig config;
  config.cut_azimuth_deg = 0.0;
  std::vector<PointCloud> clouds;
  LidarScanner scanner(config, [&](PointCloud&& c) { clouds.push_back(std::move(c)); });
  std::size_t reference_points = 0;
  {
    std::vector<PointCloud> clean;
    LidarScanner reference(config, [&](PointCloud&& c) { clean.push_back(std::move(c)); });
    for (int n = 0; n < 200; ++n) reference.on_data_packet(feed.packet(n), feed.time(n));
    ASSERT_EQ(clean.size(), 1u);
    reference_points = clean[0].points.size();
  }
  for (int n = 0; n < 200; ++n) {
    auto bytes = feed.packet(n);
    scanner.on_data_packet(bytes, feed.time(n));
    if (n % 20 == 5) {
      scanner.on_data_packet(std::span(bytes).first(600), feed.time(n));  // short
      bytes[0] = 0x12;                                                    // bad flag
      scanner.on_data_packet(bytes, feed.time(n));
      scanner.on_position_packet(std::span(bytes).first(100), feed.time(n));
    }
  }
  EXPECT_EQ(scanner.stats().rejected, 30u);
  EXPECT_NE(scanner.stats().last_error.find("position packet"), std::string::npos);
  EXPECT_EQ(scanner.stats().data_packets, 200u);
  ASSERT_EQ(clouds.size(), 1u);
  EXPECT_EQ(clouds[0].points.size(), reference_points);
}

TEST(LidarScanner, WrongConfiguredModelIsRejectedPerPacket) {
  Feed feed;  // VLP-16 packets
  ScannerConfig config;
  config.model = Model::kHdl64eS2;
  Calibration hdl64;
  for (int i = 0; i < 64; ++i) hdl64.lasers.push_back({.laser_id = i});
  config.calibration = hdl64;
  LidarScanner scanner(config, {});
  scanner.on_data_packet(feed.packet(0), feed.time(0));
  EXPECT_EQ(scanner.stats().rejected, 1u);
  EXPECT_NE(scanner.stats().last_error.find("HDL-64E"), std::string::npos);
}

TEST(LidarScanner, DualReturnRevolutionsCarryBothEchoes) {
  Feed feed(Model::kVlp16, ReturnMode::kDual);
  ScannerConfig config;
  std::vector<PointCloud> clouds;
  LidarScanner scanner(config, [&](PointCloud&& c) { clouds.push_back(std::move(c)); });
  const int packets = static_cast<int>(feed.sim.packets_per_second() * 0.25);
  for (int n = 0; n < packets; ++n) scanner.on_data_packet(feed.packet(n), feed.time(n));
  ASSERT_EQ(clouds.size(), 1u);
  EXPECT_EQ(clouds[0].return_mode, ReturnMode::kDual);
  std::size_t last = 0, strongest = 0;
  for (const LidarPoint& p : clouds[0].points)
    (p.return_type == static_cast<std::uint8_t>(ReturnType::kLast) ? last : strongest)++;
  EXPECT_EQ(last, strongest);
  EXPECT_GT(last, 5000u);
  EXPECT_NEAR(clouds[0].packets, 151, 3);  // dual mode doubles the packet rate
}

// An HDL-32E or HDL-64E calibration on a VLP-16's packets would displace points by metres
// (lasers 0..15 of another sensor have other elevations): the packets' product id and the
// calibration's laser count refuse it, packet by packet, with both named.
TEST(LidarScanner, CalibrationOfAnotherModelIsRefusedAgainstThePackets) {
  Feed feed;
  Calibration hdl64;
  hdl64.source = "64e.yaml";
  for (int i = 0; i < 64; ++i)
    hdl64.lasers.push_back({.laser_id = i, .vert_correction_rad = (-24.0 + i * 0.42) * M_PI / 180});
  for (const Calibration& wrong : {builtin_calibration(Model::kHdl32e), hdl64}) {
    SCOPED_TRACE(wrong.source);
    ScannerConfig config;
    config.calibration = wrong;
    std::vector<PointCloud> clouds;
    LidarScanner scanner(config, [&](PointCloud&& c) { clouds.push_back(std::move(c)); });
    const int packets = static_cast<int>(feed.sim.packets_per_second() * 0.25);
    for (int n = 0; n < packets; ++n) scanner.on_data_packet(feed.packet(n), feed.time(n));
    EXPECT_TRUE(clouds.empty());
    EXPECT_EQ(scanner.stats().rejected, static_cast<std::uint64_t>(packets));
    const std::string& why = scanner.stats().last_error;
    EXPECT_NE(why.find("factory byte 1205 = 0x22 (VLP-16)"), std::string::npos) << why;
    EXPECT_NE(why.find(wrong.source), std::string::npos) << why;
    EXPECT_NE(why.find("a VLP-16 has 16 lasers"), std::string::npos) << why;

    config.model = Model::kVlp16;  // configured: refused before any packet
    EXPECT_THROW(LidarScanner(config, {}), CalibrationError);
  }
}

TEST(LidarScanner, PacketsOfAnotherModelThanConfiguredAreRefused) {
  sim_lidar::SimulatorConfig vlp32c;
  vlp32c.model = Model::kVlp32c;
  vlp32c.calibration = builtin_calibration(Model::kHdl32e);  // any 32 lasers: geometry unused
  vlp32c.start_utc_ns = kStart;
  sim_lidar::VelodyneSimulator sim(vlp32c);
  std::array<std::uint8_t, kDataPacketBytes> bytes{};
  sim.data_packet(kStart, bytes);
  ScannerConfig config;
  config.model = Model::kVlp16;
  LidarScanner scanner(config, {});
  scanner.on_data_packet(bytes, kStart);
  EXPECT_EQ(scanner.stats().rejected, 1u);
  EXPECT_NE(scanner.stats().last_error.find("0x28 (VLP-32C) does not match the configured VLP-16"),
            std::string::npos)
      << scanner.stats().last_error;
}

TEST(LidarScanner, DbXmlPaddingBeyondAnHdl32eFits) {
  Calibration padded = builtin_calibration(Model::kHdl32e);
  for (int i = 32; i < 64; ++i) padded.lasers.push_back({.laser_id = i});
  EXPECT_EQ(calibration_misfit(padded, Model::kHdl32e), std::nullopt);
  padded.lasers[40].vert_correction_rad = 0.1;
  EXPECT_NE(calibration_misfit(padded, Model::kHdl32e), std::nullopt);
}

}  // namespace
}  // namespace zeus::lidar
