// candump -L record/replay over vbus, in-process and through the zeus-can CLI.
#include "zeus/can/bus_log.hpp"

#include <fstream>
#include <sstream>
#include <thread>

#include "child_process.hpp"
#include "test_frames.hpp"
#include "vbus_fixture.hpp"
#include "zeus/can/open_bus.hpp"
#include "zeus/dbc/candump.hpp"

namespace zeus::can {
namespace {

using namespace std::chrono_literals;
using test::ChildProcess;
using test::frame;
using BusLog = test::VbusTest;

const std::string kZeusCan = std::string(ZEUS_BINARY_DIR) + "/bin/zeus-can";

std::vector<dbc::CandumpRecord> parse_log(const std::string& text) {
  std::istringstream in(text);
  dbc::CandumpReader reader(in, "log");
  std::vector<dbc::CandumpRecord> out;
  while (auto next = reader.next()) {
    EXPECT_TRUE(next->ok()) << next->error_message();
    if (next->ok()) out.push_back(next->value());
  }
  return out;
}

TEST_F(BusLog, RecordWritesCandumpLogLinesWithReceiveStamps) {
  auto tx = open_bus("vbus:rec");
  auto rx = open_bus("vbus:rec");
  CanFrame fd = frame(0x7FF, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12});
  fd.fd = true;
  const std::vector<CanFrame> sent = {frame(0x123, {0xDE, 0xAD}), fd, frame(0x5, {})};
  for (const auto& f : sent) ASSERT_EQ(tx->send(f), SendResult::kSent);
  std::ostringstream out;
  RecordOptions options;
  options.max_frames = 3;
  options.duration = 5s;
  const RecordStats stats = record(*rx, out, options, nullptr);
  EXPECT_EQ(stats.frames, 3U);
  const auto records = parse_log(out.str());
  ASSERT_EQ(records.size(), 3U) << out.str();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(records[i].frame, sent[i]);
    EXPECT_EQ(records[i].interface, "rec");
    EXPECT_TRUE(records[i].has_stamp);
    EXPECT_GT(records[i].frame.stamp_ns, 1'600'000'000'000'000'000);  // realtime, like candump
  }
}

TEST_F(BusLog, RecordStopsOnRequestAndOnDuration) {
  auto rx = open_bus("vbus:idle");
  std::ostringstream out;
  RecordOptions forever;
  const auto start = std::chrono::steady_clock::now();
  int polls = 0;
  (void)record(*rx, out, forever, [&] { return ++polls > 3; });
  EXPECT_LT(std::chrono::steady_clock::now() - start, 2s);
  RecordOptions short_run;
  short_run.duration = 150ms;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(record(*rx, out, short_run, nullptr).frames, 0U);
  const auto took = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(took, 150ms);
  EXPECT_LT(took, 2s);
}

TEST_F(BusLog, ReplayKeepsTheOriginalTimingScaledBySpeed) {
  const std::string log =
      "(1700000000.000000) can0 100#01\n"
      "(1700000000.100000) can0 100#02\n"
      "(1700000000.250000) can0 100#03\n";
  for (const double speed : {1.0, 2.5}) {
    auto tx = open_bus("vbus:play");
    auto rx = open_bus("vbus:play");
    std::istringstream in(log);
    ReplayOptions options;
    options.speed = speed;
    ReplayStats stats;
    std::thread player([&] { stats = replay(*tx, in, options, nullptr); });
    std::vector<std::int64_t> stamps;
    while (stamps.size() < 3) {
      const auto got = rx->receive(2s);
      if (!got) break;
      stamps.push_back(got->stamp_ns);
    }
    player.join();
    ASSERT_EQ(stamps.size(), 3U);
    EXPECT_EQ(stats.sent, 3U);
    const double gap1_ms = static_cast<double>(stamps[1] - stamps[0]) / 1e6;
    const double gap2_ms = static_cast<double>(stamps[2] - stamps[0]) / 1e6;
    // Never early against the schedule: a gap can only shrink by how late the first frame was
    // (max_late_ns); late only by scheduling noise on a shared machine.
    const double late_ms = static_cast<double>(stats.max_late_ns) / 1e6;
    EXPECT_GE(gap1_ms, 100.0 / speed - late_ms - 3.0) << "speed " << speed;
    EXPECT_LT(gap1_ms, 100.0 / speed + 60.0) << "speed " << speed;
    EXPECT_GE(gap2_ms, 250.0 / speed - late_ms - 3.0) << "speed " << speed;
    EXPECT_LT(gap2_ms, 250.0 / speed + 60.0) << "speed " << speed;
  }
}

TEST_F(BusLog, ReplayReportsBadLinesByPlaceAndCarriesOn) {
  auto tx = open_bus("vbus:bad");
  auto rx = open_bus("vbus:bad");
  std::istringstream in(
      "(1.000000) can0 100#01\n"
      "(1.001000) can0 10G#01\n"
      "# a comment\n"
      "(1.002000) can0 100#03\n");
  ReplayOptions options;
  options.speed = 0;
  options.source_name = "drive.log";
  std::vector<std::string> complaints;
  options.on_bad_line = [&](const std::string& m) { complaints.push_back(m); };
  const ReplayStats stats = replay(*tx, in, options, nullptr);
  EXPECT_EQ(stats.sent, 2U);
  EXPECT_EQ(stats.bad_lines, 1U);
  ASSERT_EQ(complaints.size(), 1U);
  EXPECT_NE(complaints[0].find("drive.log:2:"), std::string::npos) << complaints[0];
  EXPECT_EQ(rx->receive(1s).value_or(CanFrame{}).data[0], 1);
  EXPECT_EQ(rx->receive(1s).value_or(CanFrame{}).data[0], 3);
}

TEST_F(BusLog, CliRecordsAndReplaysBetweenProcesses) {
  const std::string file = (root_ / "cli.log").string();
  ChildProcess recorder({kZeusCan, "record", "vbus:cli", file, "--count", "3", "--duration", "20"});
  ASSERT_TRUE(recorder.started());
  // The recorder is a peer once its socket file exists.
  for (int i = 0; i < 500 && socket_files("cli") == 0; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(socket_files("cli"), 1U);
  ChildProcess sender({kZeusCan, "send", "vbus:cli", "123#DEADBEEF", "1F334455#00", "7FF##1AABB"});
  EXPECT_EQ(sender.wait(10s), 0);
  EXPECT_EQ(recorder.wait(20s), 0);
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  const auto records = parse_log(text.str());
  ASSERT_EQ(records.size(), 3U) << text.str();
  EXPECT_EQ(records[0].frame.id, 0x123U);
  EXPECT_TRUE(records[1].frame.extended);
  EXPECT_TRUE(records[2].frame.fd && records[2].frame.brs);

  auto listener = open_bus("vbus:cli");
  ChildProcess player({kZeusCan, "replay", "vbus:cli", file, "--speed", "0"});
  EXPECT_EQ(player.wait(10s), 0);
  for (const auto& rec : records) {
    const auto got = listener->receive(2s);
    ASSERT_TRUE(got.has_value());
    EXPECT_EQ(*got, rec.frame);
  }
}

TEST_F(BusLog, CliRejectsBadInputWithClearMessages) {
  ChildProcess bad_uri({kZeusCan, "send", "can0", "123#00"});
  EXPECT_EQ(bad_uri.wait(5s), 2);
  ChildProcess bad_frame({kZeusCan, "send", "vbus:x", "123#0"});
  EXPECT_NE(bad_frame.wait(5s), 0);
}

}  // namespace
}  // namespace zeus::can
