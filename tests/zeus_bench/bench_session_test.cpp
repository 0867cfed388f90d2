// `./zeus bench --headless` as a user runs it: the simulators, zeusd with its drivers and the
// route follower, which must engage, drive the default route to its end and exit 0; the bench
// then stops zeusd and the simulators in order, prints the summary, writes the plot and exits 0.
// Every frame zeusd sent is judged by the independent envelope checker.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "bench_run.hpp"
#include "support/bench.hpp"
#include "support/child_process.hpp"
#include "zeus/testing/dds_domain.hpp"

namespace zeus::bench::test {
namespace {

using namespace std::chrono_literals;

TEST(BenchSession, RunsTheBenchWithTheAutonomyClientAndStopsInOrder) {
  for (const char* exe : {"zeus-bench", "zeusd", "zeus-vehicle-sim", "zeus-gnss-sim",
                          "zeus-lidar-sim", "zeus-camera-sim", "zeus-example-route-follower"}) {
    if (itest::binary(exe).empty()) GTEST_SKIP() << exe << " is not built";
  }
  const testing::DdsDomainLease domain;
  const auto dir = itest::test_dir("bench_session");
  // Headless without --duration: the bench ends when the client is done.
  BenchRun bench({"--headless", "--domain", std::to_string(domain.id()), "--bus",
                  itest::unique_bus_name("bench_session"), "--record", (dir / "bus.log").string()},
                 dir);
  EXPECT_TRUE(bench.read_until("mode=ENGAGED", 40s)) << bench.output() << bench.stderr_text();
  EXPECT_TRUE(bench.read_until("autonomy client finished (exit 0", 120s)) << bench.output();
  const auto status = bench.wait(60s);
  ASSERT_TRUE(status.has_value()) << bench.output();
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << *status << "\n" << bench.output();
  const std::string log = bench.session_log();
  EXPECT_NE(log.find("route complete"), std::string::npos) << log;
  const auto zeusd_at = log.find("stopped zeusd (exit 0)");
  EXPECT_NE(zeusd_at, std::string::npos) << log;
  for (const char* name : {"vehicle-sim", "gnss-sim", "lidar-sim", "camera-sim"}) {
    const auto at = log.find(std::string("stopped ") + name + " (exit 0)");
    EXPECT_NE(at, std::string::npos) << name << "\n" << log;
    EXPECT_GT(at, zeusd_at) << name << " stopped before zeusd\n" << log;
  }
  EXPECT_EQ(log.find("exited unexpectedly"), std::string::npos) << log;

  // The summary: the route driven to its end, mostly engaged, no fault.
  std::ifstream summary_file(bench.run_dir() / "summary.json");
  ASSERT_TRUE(summary_file.good()) << bench.run_dir();
  const auto summary = nlohmann::json::parse(summary_file);
  EXPECT_TRUE(summary.at("route_complete").get<bool>()) << summary.dump(2);
  EXPECT_GT(summary.at("route_progress_m").get<double>(),
            summary.at("route_length_m").get<double>() - 3.0)
      << summary.dump(2);
  EXPECT_GT(summary.at("engaged_s").get<double>(), 0.6 * summary.at("observed_s").get<double>())
      << summary.dump(2);
  EXPECT_TRUE(summary.at("faults").empty()) << summary.dump(2);
  EXPECT_GT(std::filesystem::file_size(bench.run_dir() / "path.png"), 10000u);

  const auto violations = itest::envelope_violations(
      dir / "bus.log", std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/profiles/zeus_dbw.yaml");
  std::string text;
  for (std::size_t i = 0; i < violations.size() && i < 20; ++i) text += violations[i] + "\n";
  EXPECT_TRUE(violations.empty()) << violations.size() << " envelope violation(s):\n" << text;
}

}  // namespace
}  // namespace zeus::bench::test
