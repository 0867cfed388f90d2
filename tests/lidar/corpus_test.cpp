// Public Velodyne captures (../shared/data/velodyne): replayed through the pcap source and the
// scanner exactly as the driver does.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>

#include "zeus/lidar/calibration.hpp"
#include "zeus/lidar/packet_source.hpp"
#include "zeus/lidar/scanner.hpp"

namespace zeus::lidar {
namespace {

const std::filesystem::path kVelodyne = std::filesystem::path(ZEUS_SHARED_DATA) / "velodyne";

#define REQUIRE_CORPUS(path)          \
  if (!std::filesystem::exists(path)) \
  GTEST_SKIP() << "shared corpus not present: " << (path) << " (see docs/lidar.md)"

struct Replay {
  std::vector<PointCloud> clouds;
  ScannerStats stats;
  std::optional<Model> model;
  TimeSource time_source = TimeSource::kHost;
  std::uint16_t first_azimuth = 0;
};

Replay replay(const std::filesystem::path& pcap, ScannerConfig config,
              const std::string& options = "") {
  Replay out;
  LidarScanner scanner(std::move(config),
                       [&](PointCloud&& cloud) { out.clouds.push_back(std::move(cloud)); });
  auto source = open_packet_source("pcap:" + pcap.string() + options);
  SourcePacket packet;
  while (!source->finished()) {
    if (!source->next(packet, 1000)) continue;
    if (packet.port == PacketPort::kData) {
      scanner.on_data_packet(packet.payload, packet.receive_utc_ns);
    } else {
      scanner.on_position_packet(packet.payload, packet.receive_utc_ns);
    }
  }
  out.stats = scanner.stats();
  out.model = scanner.model();
  out.time_source = scanner.time_source();
  return out;
}

// First block azimuth of the first data packet of a capture, degrees.
double first_azimuth_deg(const std::filesystem::path& pcap) {
  auto source = open_packet_source("pcap:" + pcap.string());
  SourcePacket packet;
  while (source->next(packet, 1000))
    if (packet.port == PacketPort::kData) {
      DataPacket decoded;
      EXPECT_FALSE(decode_data_packet(packet.payload, decoded));
      return decoded.blocks[0].azimuth / 100.0;
    }
  ADD_FAILURE() << "no data packet in " << pcap;
  return 0;
}

void expect_plausible(const PointCloud& cloud, int lasers, double max_range_m) {
  std::set<int> rings;
  double min_range = 1e9, max_range = 0;
  for (const LidarPoint& p : cloud.points) {
    ASSERT_LT(p.ring, lasers);
    ASSERT_LT(p.laser_id, lasers);
    rings.insert(p.ring);
    const double range = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    min_range = std::min(min_range, range);
    max_range = std::max(max_range, range);
    ASSERT_TRUE(std::isfinite(p.intensity));
    ASSERT_GE(p.time_s, 0.0f);
    ASSERT_LT(p.time_s, 0.2f);  // one revolution at >= 5 Hz
  }
  EXPECT_EQ(static_cast<int>(rings.size()), lasers) << "every ring should see something";
  EXPECT_GT(min_range, 0.3);
  EXPECT_LT(max_range, max_range_m);
}

TEST(LidarCorpus, Vlp16CaptureDetectsModelAndDecodesOneRevolution) {
  const auto pcap = kVelodyne / "vlp16_rust-lidar-utils.pcap";
  REQUIRE_CORPUS(pcap);
  ScannerConfig config;  // model detected from the packets
  config.cut_azimuth_deg = first_azimuth_deg(pcap) + 5.0;
  const Replay r = replay(pcap, config);
  ASSERT_TRUE(r.model.has_value());
  // This capture's factory byte says 0x21 (early VLP-16 firmware); timing says VLP-16.
  EXPECT_EQ(*r.model, Model::kVlp16);
  EXPECT_EQ(r.stats.rejected, 0u) << r.stats.last_error;
  EXPECT_EQ(r.stats.data_packets, 84u);
  EXPECT_EQ(r.stats.position_packets, 16u);
  ASSERT_EQ(r.clouds.size(), 1u);
  const PointCloud& cloud = r.clouds[0];
  EXPECT_EQ(cloud.rings, 16);
  // 10 Hz: 360 deg / (12 blocks x 0.4 deg) = 75 packets; 24 x 16 returns each at most.
  EXPECT_NEAR(cloud.packets, 76, 2);
  EXPECT_GT(cloud.points.size(), 10000u);
  EXPECT_LE(cloud.points.size(), 76u * 384u);
  expect_plausible(cloud, 16, 100.0);
  EXPECT_EQ(cloud.lost_packets, 0u);
  EXPECT_EQ(r.time_source, TimeSource::kHost);  // its position packets carry no NMEA
}

TEST(LidarCorpus, Hdl32eCaptureDetectsModelAndJoinsGprmcTime) {
  const auto pcap = kVelodyne / "hdl32e_rust-lidar-utils.pcap";
  REQUIRE_CORPUS(pcap);
  ScannerConfig config;
  const Replay r = replay(pcap, config);
  ASSERT_TRUE(r.model.has_value());
  EXPECT_EQ(*r.model, Model::kHdl32e);
  EXPECT_EQ(r.stats.rejected, 0u) << r.stats.last_error;
  EXPECT_EQ(r.stats.data_packets, 876u);
  EXPECT_EQ(r.stats.position_packets, 100u);
  ASSERT_GE(r.clouds.size(), 3u);
  // This unit spins near 700 rpm: about 0.195 deg per block, 154 packets per revolution.
  for (const PointCloud& cloud : r.clouds) {
    EXPECT_EQ(cloud.rings, 32);
    EXPECT_NEAR(cloud.packets, 154, 3);
    EXPECT_GT(cloud.points.size(), 30000u);
    expect_plausible(cloud, 32, 100.0);
    EXPECT_EQ(cloud.lost_packets, 0u);
  }
  // $GPRMC,220243,A,...,111212: 2012-12-11; no PPS in this capture, so offset-joined.
  EXPECT_EQ(r.time_source, TimeSource::kGnss);
  const std::int64_t dec_11_2012_ns = 1355184000LL * 1'000'000'000;
  EXPECT_GE(r.clouds.back().stamp_ns, dec_11_2012_ns + 22LL * 3600 * 1'000'000'000);
  EXPECT_LT(r.clouds.back().stamp_ns, dec_11_2012_ns + 23LL * 3600 * 1'000'000'000);
  // Consecutive revolutions one period apart: 154 packets x 553 us.
  const double gap_s = static_cast<double>(r.clouds[2].stamp_ns - r.clouds[1].stamp_ns) * 1e-9;
  EXPECT_NEAR(gap_s, 154 * 12 * 46.08e-6, 0.002);
}

TEST(LidarCorpus, Hdl32eCaptureWithCalibrationFileMatchesBuiltin) {
  const auto pcap = kVelodyne / "hdl32e_rust-lidar-utils.pcap";
  REQUIRE_CORPUS(pcap);
  ScannerConfig from_file;
  from_file.model = Model::kHdl32e;
  from_file.calibration = load_calibration(kVelodyne / "calibration" / "32db.yaml");
  ScannerConfig builtin;
  builtin.model = Model::kHdl32e;
  const Replay a = replay(pcap, from_file), b = replay(pcap, builtin);
  ASSERT_EQ(a.clouds.size(), b.clouds.size());
  ASSERT_FALSE(a.clouds.empty());
  ASSERT_EQ(a.clouds[0].points.size(), b.clouds[0].points.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.clouds[0].points.size(); ++i) {
    const LidarPoint &p = a.clouds[0].points[i], &q = b.clouds[0].points[i];
    worst = std::max(worst, static_cast<double>(std::hypot(p.x - q.x, p.y - q.y, p.z - q.z)));
    ASSERT_EQ(p.ring, q.ring);
  }
  EXPECT_LT(worst, 0.01);  // yaml rounds elevations to 0.01 degree
}

TEST(LidarCorpus, PcapRealTimeReplayFollowsCaptureClock) {
  const auto pcap = kVelodyne / "vlp16_rust-lidar-utils.pcap";
  REQUIRE_CORPUS(pcap);
  auto source = open_packet_source("pcap:" + pcap.string() + "?rate=realtime");
  SourcePacket packet;
  std::int64_t first = 0, last = 0;
  const auto start = std::chrono::steady_clock::now();
  while (!source->finished())
    if (source->next(packet, 1000)) {
      if (first == 0) first = packet.receive_utc_ns;
      last = packet.receive_utc_ns;
    }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double capture_s = static_cast<double>(last - first) * 1e-9;
  ASSERT_GT(capture_s, 0.05);
  EXPECT_GE(wall_s, capture_s * 0.95);
}

}  // namespace
}  // namespace zeus::lidar
