// `./zeus bench --headless` as a user runs it: zeus-sim with the default scenario, zeusd with its
// drivers on the world's sensors and the route follower localising from zeusd's GNSS, which must
// engage, drive the scenario's route to its end and exit 0; the bench then stops zeusd and the
// world in order, prints the summary with the judge's verdict, writes the plot and exits 0.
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
  for (const char* exe : {"zeus-bench", "zeusd", "zeus-sim", "zeus-example-route-follower"}) {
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
  const auto sim_at = log.find("stopped zeus-sim (exit 0)");
  EXPECT_NE(sim_at, std::string::npos) << log;
  EXPECT_GT(sim_at, zeusd_at) << "zeus-sim stopped before zeusd\n" << log;
  EXPECT_EQ(log.find("exited unexpectedly"), std::string::npos) << log;
  // The follower localised from zeusd's GNSS stream, and the live line carried the judge.
  EXPECT_NE(log.find("localization gnss"), std::string::npos) << log;
  EXPECT_NE(log.find("judge: lane_crossings="), std::string::npos) << log;
  EXPECT_NE(log.find("red lights run"), std::string::npos) << log;  // the judge's table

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
  // zeus-sim's final verdict: it saw the same drive (the route's length, its end reached).
  ASSERT_TRUE(summary.at("judge").is_object()) << summary.dump(2);
  EXPECT_TRUE(summary.at("judge_final").get<bool>()) << summary.dump(2);
  EXPECT_GT(summary.at("judge").at("route_progress").get<double>(), 0.95) << summary.dump(2);
  EXPECT_EQ(summary.at("judge").at("counts").at("collisions").get<int>(), 0) << summary.dump(2);
  EXPECT_GT(std::filesystem::file_size(bench.run_dir() / "path.png"), 10000u);

  const auto violations = itest::envelope_violations(
      dir / "bus.log", std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/profiles/zeus_dbw.yaml");
  std::string text;
  for (std::size_t i = 0; i < violations.size() && i < 20; ++i) text += violations[i] + "\n";
  EXPECT_TRUE(violations.empty()) << violations.size() << " envelope violation(s):\n" << text;
}

}  // namespace
}  // namespace zeus::bench::test
