// The recorder on a DDS domain of its own: samples a real writer publishes, and CAN frames,
// land in MCAP files that rotate by size; each file opens alone in @mcap/core (every CRC and
// index checked) and every message decodes; the files hold what the recorder counted.
#include "zeus/interface/recorder.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "node_mcap.hpp"
#include "zeus/interface/endpoint.hpp"
#include "zeus/interface/messages.hpp"
#include "zeus/interface/time.hpp"
#include "zeus/testing/dds_domain.hpp"

namespace zeus::interface {
namespace {

using namespace std::chrono_literals;

TEST(McapRecorder, RotatingFilesEachOpenAloneAndHoldEveryRecordedMessage) {
  std::string why;
  const auto modules = zeus::testing::mcap_node_modules(why);
  if (modules.empty()) GTEST_SKIP() << why;
  const zeus::testing::DdsDomainLease domain;
  const auto dir = std::filesystem::path(ZEUS_BINARY_DIR) / "mcap_recorder_test";
  std::filesystem::remove_all(dir);
  RecorderConfig config;
  config.dir = dir;
  config.prefix = "rot";
  config.rotate_bytes = 64 * 1024;
  config.dds.domain_id = domain.id();
  Recorder recorder(config);

  DdsConfig dds;
  dds.domain_id = domain.id();
  const Entity participant(create_participant(dds));
  const Writer<PointCloud2> clouds(participant.get(), "rt/zeus/lidar/test/points", nullptr);
  const Writer<VehicleState> states(participant.get(), "rt/zeus/vehicle/state", nullptr);
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while ((clouds.matched_readers() == 0 || states.matched_readers() == 0) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  ASSERT_GT(clouds.matched_readers(), 0u) << "the recorder did not discover the writers";
  ASSERT_GT(states.matched_readers(), 0u);

  std::vector<std::uint8_t> points(24 * 1000, 0x5A);
  PointField x{};
  x.name = const_cast<char*>("x");
  x.datatype = 7;
  x.count = 1;
  for (int i = 0; i < 20; ++i) {
    PointCloud2 cloud{};
    cloud.header.stamp = to_time(1'800'000'000'000'000'000LL + i * 100'000'000LL);
    cloud.header.frame_id = const_cast<char*>("lidar");
    cloud.height = 1;
    cloud.width = 1000;
    cloud.point_step = 24;
    cloud.row_step = 24 * 1000;
    cloud.is_dense = true;
    borrow(cloud.fields, &x, 1);
    borrow(cloud.data, points.data(), points.size());
    ASSERT_TRUE(clouds.write(cloud));
    for (int j = 0; j < 10; ++j) {
      VehicleState state{};
      state.header.stamp = cloud.header.stamp;
      state.speed_mps = i + j * 0.1;
      state.gear = 4;
      ASSERT_TRUE(states.write(state));
    }
    dbc::CanFrame frame;
    frame.id = 0x100 + static_cast<std::uint32_t>(i);
    frame.len = 8;
    frame.data[7] = static_cast<std::uint8_t>(i);
    frame.stamp_ns = 1'800'000'000'000'000'000LL + i * 100'000'000LL;
    recorder.record_can_frame("vcan0", frame, i % 2 == 0);
    std::this_thread::sleep_for(20ms);
  }
  std::this_thread::sleep_for(300ms);  // the last samples reach the recorder's readers
  recorder.stop();
  const RecorderStats stats = recorder.stats();
  ASSERT_GE(stats.files.size(), 3u) << "20 clouds of 24 kB rotate at 64 kB";
  EXPECT_EQ(stats.per_topic.at("can/vcan0"), 20u);
  EXPECT_GE(stats.per_topic.at("rt/zeus/lidar/test/points"), 15u);  // best effort, loopback

  std::string report;
  ASSERT_EQ(zeus::testing::check_mcap(modules, stats.files, dir / "check.json", report), 0)
      << report;
  const auto summary = nlohmann::json::parse(report);
  EXPECT_EQ(summary["files"], stats.files.size());
  EXPECT_EQ(summary["messages"], stats.messages);
  for (const auto& [topic, count] : stats.per_topic)
    EXPECT_EQ(summary["topics"].value(topic, 0u), count) << topic;
  EXPECT_EQ(summary["first"]["rt/zeus/lidar/test/points"]["width"], 1000);
  EXPECT_EQ(summary["first"]["rt/zeus/vehicle/state"]["gear"], 4);
  EXPECT_EQ(summary["first"]["can/vcan0"]["id"], 0x100);
}

// A burst larger than the hand-over queue: nothing blocks the caller, every frame is either in
// the file (on its bus's channel) or counted as dropped.
TEST(McapRecorder, ACanBurstBeyondTheQueueIsWrittenOrCountedNeverHeld) {
  std::string why;
  const auto modules = zeus::testing::mcap_node_modules(why);
  if (modules.empty()) GTEST_SKIP() << why;
  const zeus::testing::DdsDomainLease domain;
  const auto dir = std::filesystem::path(ZEUS_BINARY_DIR) / "mcap_recorder_burst_test";
  std::filesystem::remove_all(dir);
  RecorderConfig config;
  config.dir = dir;
  config.prefix = "burst";
  config.dds.domain_id = domain.id();
  Recorder recorder(config);
  constexpr std::uint64_t kFrames = 3 * Recorder::kMaxPendingCanFrames;
  for (std::uint64_t i = 0; i < kFrames; ++i) {
    dbc::CanFrame frame;
    frame.id = 0x200;
    frame.len = 8;
    frame.data[0] = static_cast<std::uint8_t>(i);
    frame.stamp_ns = 1'800'000'000'000'000'000LL + static_cast<std::int64_t>(i) * 1000;
    recorder.record_can_frame(i % 2 ? "can1" : "can0", frame, false);
  }
  recorder.stop();
  const RecorderStats stats = recorder.stats();
  const std::uint64_t written = stats.per_topic.at("can/can0") + stats.per_topic.at("can/can1");
  EXPECT_EQ(written + stats.can_frames_dropped, kFrames);
  EXPECT_GE(written, Recorder::kMaxPendingCanFrames);  // at least one queue's worth
  std::string report;
  ASSERT_EQ(zeus::testing::check_mcap(modules, stats.files, dir / "check.json", report), 0)
      << report;
  const auto summary = nlohmann::json::parse(report);
  EXPECT_EQ(summary["topics"].value("can/can0", 0u), stats.per_topic.at("can/can0"));
  EXPECT_EQ(summary["first"]["can/can0"]["data"][0], 0);
}

}  // namespace
}  // namespace zeus::interface
