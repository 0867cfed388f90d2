// The whole bench recorded as a user would: `zeus-bench --headless --duration S` with the route
// follower driving, and `zeus-record DIR --domain D --can vbus:BUS` beside it on the bench's
// domain and bus from the moment the bench holds the domain. The recording must open in @mcap/core
// with every CRC and index checked, every message must decode against its schema, and every stream
// must be there at a rate plausible for what produces it: CAN both ways per message at its DBC
// cycle time, GNSS, LIDAR, camera, vehicle state, supervisor status, the client's commands and
// heartbeats. ZEUS_TEST_RECORDING_SECONDS sets the bench's duration (default 20).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "../mcap/node_mcap.hpp"
#include "bench_run.hpp"
#include "support/bench.hpp"
#include "support/child_process.hpp"
#include "zeus/dbc/parser.hpp"
#include "zeus/testing/dds_domain.hpp"

namespace zeus::bench::test {
namespace {

using namespace std::chrono_literals;

struct Stream {
  const char* topic;
  double min_hz, max_hz;
  const char* why;
};

// What the bench's producers send (autonomy/bench/src/plan.cpp, zeusd's defaults): half to
// one and a half times it, so a loaded machine passes and a stream at the wrong rate does not.
const Stream kStreams[] = {
    {"rt/zeus/vehicle/state", 50, 200, "every control step: 100 Hz and on each command"},
    {"rt/zeus/supervisor/status", 10, 40, "20 Hz plus every transition"},
    {"rt/zeus/command", 25, 75, "the route follower commands at 50 Hz"},
    {"rt/zeus/heartbeat", 50, 150,
     "every zeus_client heartbeats each 20 ms: the bench's view and the route follower"},
    {"rt/zeus/gnss/gnss/fix", 5, 15, "zeus-gnss-sim's 10 Hz epochs"},
    {"rt/zeus/lidar/lidar/points", 5, 15, "600 rpm: 10 revolutions a second"},
    {"rt/zeus/camera/front/image_raw/compressed", 10, 30, "zeus-camera-sim's 20 Hz stream"},
};

double rate_hz(const nlohmann::json& summary, const std::string& topic) {
  const double count = summary["topics"].value(topic, 0.0);
  const double span = summary["span_s"].value(topic, 0.0);
  return span > 0 ? (count - 1) / span : 0.0;
}

TEST(BenchRecording, TheWholeBenchRecordsAndEveryMessageDecodes) {
  for (const char* exe :
       {"zeus-bench", "zeusd", "zeus-vehicle-sim", "zeus-gnss-sim", "zeus-lidar-sim",
        "zeus-camera-sim", "zeus-example-route-follower", "zeus-record"}) {
    if (itest::binary(exe).empty()) GTEST_SKIP() << exe << " is not built";
  }
  std::string why;
  const auto modules = zeus::testing::mcap_node_modules(why);
  if (modules.empty()) GTEST_SKIP() << why;
  const char* seconds_env = std::getenv("ZEUS_TEST_RECORDING_SECONDS");
  const int seconds = seconds_env ? std::atoi(seconds_env) : 20;
  ASSERT_GE(seconds, 5) << "ZEUS_TEST_RECORDING_SECONDS=" << seconds_env;

  const testing::DdsDomainLease domain;
  const auto dir = itest::test_dir("bench_recording");
  const auto mcap_dir = dir / "mcap";
  std::filesystem::remove_all(mcap_dir);
  const std::string bus = itest::unique_bus_name("bench_recording");
  BenchRun bench({"--headless", "--duration", std::to_string(seconds), "--domain",
                  std::to_string(domain.id()), "--bus", bus},
                 dir);
  // The bench refuses a domain another participant is on: the recorder joins once it holds it.
  ASSERT_TRUE(bench.read_until("held for this bench", 30s))
      << bench.output() << bench.stderr_text();
  itest::ChildProcess recorder({itest::binary("zeus-record").string(), mcap_dir.string(),
                                "--domain", std::to_string(domain.id()), "--can", "vbus:" + bus},
                               dir / "zeus-record.log");
  // Below the simulated sensors: on a loaded 2-core machine the recorder's copying and
  // compression must not starve the LIDAR into a stale-driver safe stop.
  recorder.set_nice(5);
  const auto status = bench.wait(std::chrono::seconds(seconds + 90));
  ASSERT_TRUE(status.has_value()) << bench.output();
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << *status << "\n" << bench.output();
  EXPECT_EQ(bench.session_log().find("exited unexpectedly"), std::string::npos)
      << bench.session_log();
  recorder.signal(SIGINT);
  ASSERT_EQ(recorder.exit_code(30s).value_or(-1), 0) << recorder.log();

  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(mcap_dir))
    if (entry.path().extension() == ".mcap") files.push_back(entry.path());
  ASSERT_FALSE(files.empty()) << "no .mcap in " << mcap_dir << "\n" << recorder.log();
  std::string report;
  const int rc = zeus::testing::check_mcap(modules, files, dir / "check.json", report);
  ASSERT_EQ(rc, 0) << report;
  const auto summary = nlohmann::json::parse(report);
  std::printf("recorded %d s of the bench: %s\n", seconds, summary["topics"].dump().c_str());
  EXPECT_GT(summary["compression"].value("zstd", 0), 0) << "zeus-record compresses with zstd";

  for (const Stream& s : kStreams) {
    const double hz = rate_hz(summary, s.topic);
    std::printf("  %-44s %6.1f Hz\n", s.topic, hz);
    EXPECT_GE(hz, s.min_hz) << s.topic << " (" << s.why << ")\n" << report;
    EXPECT_LE(hz, s.max_hz) << s.topic << " (" << s.why << ")\n" << report;
  }
  EXPECT_EQ(summary["first"]["rt/zeus/supervisor/status"].value("vehicle_profile", ""), "zeus_dbw");
  EXPECT_FALSE(summary["first"]["rt/zeus/command"].value("commander_name", "").empty()) << report;

  // CAN both ways: every message of the profile's DBC, zeusd's commands and the ECU's reports,
  // near its cycle time (zeusd sends a command frame on the tick and on each command: up to 2x).
  const std::string can_topic = "can/" + bus;
  ASSERT_TRUE(summary["can_ids"].contains(can_topic)) << report;
  const double can_span = summary["span_s"].value(can_topic, 0.0);
  const auto dbc = dbc::parse_file(std::filesystem::path(ZEUS_SOURCE_DIR) / "dbc/zeus_dbw.dbc");
  ASSERT_TRUE(dbc) << dbc.error_message();
  int commands = 0, reports = 0;
  for (const auto& message : dbc.value().messages) {
    if (!message.cycle_time_ms) continue;
    const double nominal = 1000.0 / *message.cycle_time_ms;
    const double hz =
        summary["can_ids"][can_topic].value(std::to_string(message.id), 0.0) / can_span;
    std::printf("  %-44s %6.1f Hz (DBC %.0f Hz)\n", message.name.c_str(), hz, nominal);
    EXPECT_GE(hz, 0.5 * nominal) << message.name;
    EXPECT_LE(hz, 2.0 * nominal) << message.name;
    (message.sender == "ZEUSD" ? commands : reports) += hz > 0;
  }
  EXPECT_GT(commands, 0) << "no frame zeusd sent";
  EXPECT_GT(reports, 0) << "no frame the ECU sent";
}

}  // namespace
}  // namespace zeus::bench::test
