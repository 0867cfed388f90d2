// The bench on the world simulator as a user first meets it: `./zeus bench --headless --duration
// 60` on the default scenario must complete the route with zeusd ENGAGED most of the run, no
// safety fault, the judge's counts in the live line and its verdict in the summary, and the
// plot written; and `--secure` must drive the same way over DDS Security with the key set it
// made for the run (zeusd and the client each on its own identity).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "bench_run.hpp"
#include "support/child_process.hpp"
#include "zeus/testing/dds_domain.hpp"

namespace zeus::bench::test {
namespace {

using namespace std::chrono_literals;

bool built() {
  for (const char* exe :
       {"zeus-bench", "zeusd", "zeus-sim", "zeus-example-route-follower", "zeusctl"}) {
    if (itest::binary(exe).empty()) return false;
  }
  return true;
}

nlohmann::json summary_of(const BenchRun& bench) {
  std::ifstream in(bench.run_dir() / "summary.json");
  if (!in) return nullptr;
  return nlohmann::json::parse(in, nullptr, false);
}

std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(BenchWorld, SixtyHeadlessSecondsCompleteTheDefaultRouteEngaged) {
  if (!built()) GTEST_SKIP() << "zeus-bench, zeusd, zeus-sim, the route follower or zeusctl";
  const testing::DdsDomainLease domain;
  const auto dir = itest::test_dir("bench_world_60s");
  BenchRun bench({"--headless", "--duration", "60", "--domain", std::to_string(domain.id()),
                  "--bus", itest::unique_bus_name("bench_world")},
                 dir);
  EXPECT_TRUE(bench.read_until("mode=ENGAGED", 40s)) << bench.output() << bench.stderr_text();
  const auto status = bench.wait(150s);
  ASSERT_TRUE(status.has_value()) << bench.output();
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << *status << "\n" << bench.output();
  const std::string log = bench.session_log();
  EXPECT_NE(log.find("stopping the bench (duration: --duration 60 s elapsed)"), std::string::npos)
      << log;
  EXPECT_NE(log.find("route complete"), std::string::npos) << log;
  EXPECT_NE(log.find("judge: lane_crossings="), std::string::npos) << log;
  EXPECT_EQ(log.find("exited unexpectedly"), std::string::npos) << log;

  const auto summary = summary_of(bench);
  ASSERT_TRUE(summary.is_object()) << bench.run_dir();
  EXPECT_TRUE(summary.at("route_complete").get<bool>()) << summary.dump(2);
  EXPECT_GT(summary.at("engaged_s").get<double>(), 0.5 * summary.at("observed_s").get<double>())
      << summary.dump(2);
  EXPECT_TRUE(summary.at("faults").empty()) << summary.dump(2);
  ASSERT_TRUE(summary.at("judge").is_object()) << summary.dump(2);
  EXPECT_TRUE(summary.at("judge_final").get<bool>()) << summary.dump(2);
  EXPECT_TRUE(summary.at("judge").at("route_completed").get<bool>()) << summary.dump(2);
  // The judge's summary table is in the printed summary too.
  EXPECT_NE(log.find("lane-boundary crossings"), std::string::npos) << log;
  EXPECT_GT(std::filesystem::file_size(bench.run_dir() / "path.png"), 10000u);
}

TEST(BenchWorld, ASecuredBenchDrivesOnItsOwnKeySet) {
  if (!built()) GTEST_SKIP() << "zeus-bench, zeusd, zeus-sim, the route follower or zeusctl";
  const testing::DdsDomainLease domain;
  const auto dir = itest::test_dir("bench_world_secure");
  BenchRun bench({"--secure", "--headless", "--duration", "25", "--domain",
                  std::to_string(domain.id()), "--bus", itest::unique_bus_name("bench_secure")},
                 dir);
  EXPECT_TRUE(bench.read_until("mode=ENGAGED", 60s)) << bench.output() << bench.stderr_text();
  const auto status = bench.wait(90s);
  ASSERT_TRUE(status.has_value()) << bench.output();
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << *status << "\n" << bench.output();
  const std::string log = bench.session_log();
  EXPECT_NE(log.find("secured link: keys in"), std::string::npos) << log;
  EXPECT_EQ(log.find("exited unexpectedly"), std::string::npos) << log;

  // zeusd ran on its identity (never the unsecured switch) and said so.
  const auto config = file_text(bench.run_dir() / "zeusd.yaml");
  EXPECT_NE(config.find("identity: " + (bench.run_dir() / "keys/identities/zeusd").string()),
            std::string::npos)
      << config;
  EXPECT_EQ(config.find("unsecured_anyone_may_command"), std::string::npos) << config;
  EXPECT_NE(file_text(bench.run_dir() / "zeusd.log").find("security=identity:"), std::string::npos);

  const auto summary = summary_of(bench);
  ASSERT_TRUE(summary.is_object()) << bench.run_dir();
  EXPECT_GT(summary.at("commands_accepted").get<std::uint64_t>(), 200u) << summary.dump(2);
  EXPECT_GT(summary.at("route_progress_m").get<double>(), 30.0) << summary.dump(2);
  EXPECT_TRUE(summary.at("faults").empty()) << summary.dump(2);
}

}  // namespace
}  // namespace zeus::bench::test
