// The simulated device through real calibrations: what zeus-lidar-sim encodes, the driver's
// decoder must give back. The simulator loads the yaml, the decoder the db.xml where both exist,
// so the two parsers are checked against each other too.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "zeus/lidar/decoder.hpp"
#include "zeus/lidar/scanner.hpp"
#include "zeus/sim_lidar/velodyne_simulator.hpp"

namespace zeus::lidar {
namespace {

const std::filesystem::path kCalibration =
    std::filesystem::path(ZEUS_SHARED_DATA) / "velodyne" / "calibration";
constexpr std::int64_t kStart = 1797156000LL * 1'000'000'000;

#define REQUIRE_CORPUS(path) \
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared corpus not present: " << (path)

struct RoundTrip {
  std::size_t returns = 0;
  double worst_m = 0;
  double resolution_m = 0;
};

RoundTrip round_trip(Model model, const std::filesystem::path& sim_file,
                     const std::filesystem::path& decoder_file, int packets) {
  sim_lidar::SimulatorConfig config;
  config.model = model;
  config.calibration = load_calibration(sim_file);
  config.start_utc_ns = kStart;
  sim_lidar::VelodyneSimulator sim(config);
  VelodyneDecoder decoder(model, load_calibration(decoder_file),
                          DecoderOptions{.min_range_m = 0.0});
  RoundTrip out;
  out.resolution_m = decoder.calibration().distance_resolution_m;
  const double period_ns = 1e9 / sim.packets_per_second();
  // Spread packets over a whole turn so every azimuth region of the scene is seen.
  const int stride = static_cast<int>(sim.packets_per_second() / 10) / packets + 1;
  for (int n = 0; n < packets; ++n) {
    std::array<std::uint8_t, kDataPacketBytes> bytes{};
    std::vector<sim_lidar::TruthReturn> truth;
    sim.data_packet(kStart + static_cast<std::int64_t>(n * stride * period_ns), bytes, &truth);
    DataPacket packet;
    EXPECT_FALSE(decode_data_packet(bytes, packet));
    std::vector<LidarPoint> points;
    decoder.decode(packet, 0.0f, points);
    EXPECT_EQ(points.size(), truth.size());
    for (std::size_t i = 0; i < std::min(points.size(), truth.size()); ++i) {
      EXPECT_EQ(points[i].laser_id, truth[i].laser);
      const double error =
          std::hypot(points[i].x - truth[i].surface.x, points[i].y - truth[i].surface.y,
                     points[i].z - truth[i].surface.z);
      if (error > out.worst_m && std::getenv("ZEUS_DEBUG_ROUNDTRIP"))
        std::printf("laser %d az %u raw %u err %.5f at (%.3f %.3f %.3f)\n", truth[i].laser,
                    truth[i].azimuth, truth[i].raw_distance, error, truth[i].surface.x,
                    truth[i].surface.y, truth[i].surface.z);
      out.worst_m = std::max(out.worst_m, error);
    }
    out.returns += truth.size();
  }
  return out;
}

TEST(LidarSimRoundTrip, Hdl64eS2SztakiDecodesBackWithin2mm) {
  REQUIRE_CORPUS(kCalibration / "64e_s2.1-sztaki.xml");
  const RoundTrip r = round_trip(Model::kHdl64eS2, kCalibration / "64e_s2.1-sztaki.yaml",
                                 kCalibration / "64e_s2.1-sztaki.xml", 150);
  EXPECT_GT(r.returns, 20000u);  // ground, car, wall, post, van
  EXPECT_LT(r.worst_m, 0.002);
  EXPECT_LT(r.worst_m, 0.5 * r.resolution_m + 1e-4);
  RecordProperty("worst_error_mm", std::to_string(r.worst_m * 1000));
}

TEST(LidarSimRoundTrip, OtherModelsDecodeBackWithin2mm) {
  REQUIRE_CORPUS(kCalibration / "VeloView-VLP-32C.yaml");
  for (const auto& [model, file] :
       {std::pair{Model::kVlp16, "VLP16db.yaml"},
        std::pair{Model::kVlp32c, "VeloView-VLP-32C.yaml"}, std::pair{Model::kHdl32e, "32db.xml"},
        std::pair{Model::kHdl64eS3, "64e_s3-xiesc.yaml"}}) {
    const RoundTrip r = round_trip(model, kCalibration / file, kCalibration / file, 60);
    EXPECT_GT(r.returns, 2000u) << file;
    // Half a range count is the quantisation bound (VLP-32C counts are 4 mm).
    EXPECT_LT(r.worst_m, 0.5 * r.resolution_m + 1e-4) << file;
  }
}

TEST(LidarSimRoundTrip, Hdl64eScannerBuildsFullRevolutionsFromTheSimulator) {
  REQUIRE_CORPUS(kCalibration / "64e_s2.1-sztaki.xml");
  sim_lidar::SimulatorConfig config;
  config.model = Model::kHdl64eS2;
  config.calibration = load_calibration(kCalibration / "64e_s2.1-sztaki.yaml");
  config.start_utc_ns = kStart;
  sim_lidar::VelodyneSimulator sim(config);
  ScannerConfig scanner_config;  // model detected from the lower blocks
  scanner_config.calibration = load_calibration(kCalibration / "64e_s2.1-sztaki.xml");
  std::vector<PointCloud> clouds;
  LidarScanner scanner(scanner_config, [&](PointCloud&& c) { clouds.push_back(std::move(c)); });
  const double period_ns = 1e9 / sim.packets_per_second();
  std::array<std::uint8_t, kDataPacketBytes> bytes{};
  std::array<std::uint8_t, kPositionPacketBytes> position{};
  for (int n = 0; n < 3472 / 4; ++n) {  // 0.25 s: two whole turns
    const std::int64_t t = kStart + static_cast<std::int64_t>(n * period_ns);
    if (n % 347 == 0) {
      sim.position_packet(t, 43.66, -79.39, position);
      scanner.on_position_packet(position, t);
    }
    sim.data_packet(t, bytes);
    scanner.on_data_packet(bytes, t + 3'000'000);  // received 3 ms late: must not matter
  }
  ASSERT_EQ(clouds.size(), 2u);
  EXPECT_EQ(scanner.model(), Model::kHdl64eS2);
  EXPECT_EQ(scanner.time_source(), TimeSource::kGnssPps);
  EXPECT_EQ(clouds[1].rings, 64);
  EXPECT_NEAR(clouds[1].packets, 347, 2);
  EXPECT_GT(clouds[1].points.size(), 60000u);
  // Exactly the sensor's clock: second revolution starts one turn (0.1 s) after the first.
  EXPECT_EQ(clouds[0].stamp_ns, kStart);
  EXPECT_NEAR(static_cast<double>(clouds[1].stamp_ns - kStart), 1e8, 5e4);
}

}  // namespace
}  // namespace zeus::lidar
