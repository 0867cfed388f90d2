// Deadlines under load: zeusd with control.realtime_priority (SCHED_FIFO control and DDS
// receive threads, memory locked, stack pre-faulted) keeps its 10 ms period while stress-ng
// loads two CPUs and thrashes memory beside it, with a client streaming and the car engaged.
// Reports step lateness p50/p99/max from zeusd's own status line; asserts no FAULT and
// p99 <= 1 ms. Label `load` (not run by the integration set: it loads the whole machine); its
// figures describe the machine it ran on, not a record.
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdio>
#include <optional>
#include <regex>
#include <sstream>
#include <thread>

#include "support/bench.hpp"

namespace zeus::itest {
namespace {

using namespace std::chrono_literals;

struct Lateness {
  long p50_us = -1, p99_us = -1, max_us = -1, overruns = -1;
};

// The newest status line's figures.
std::optional<Lateness> lateness(const std::string& zeusd_log) {
  const std::regex line(
      R"(status mode=\S+ .* overruns=(\d+) max_work_us=\d+ late_p50_us=(\d+) late_p99_us=(\d+) late_max_us=(\d+))");
  std::optional<Lateness> latest;
  std::istringstream in(zeusd_log);
  std::string text;
  while (std::getline(in, text)) {
    std::smatch m;
    if (std::regex_search(text, m, line)) {
      latest = Lateness{std::stol(m[2]), std::stol(m[3]), std::stol(m[4]), std::stol(m[1])};
    }
  }
  return latest;
}

TEST(ZeusdLoad, RealtimePriorityKeepsThePeriodBesideStressNg) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  if (!realtime_permitted()) GTEST_SKIP() << realtime_note();
  const std::filesystem::path stress_ng = "/usr/bin/stress-ng";
  if (!std::filesystem::exists(stress_ng)) {
    GTEST_SKIP() << "stress-ng is not installed (./zeus deps installs it)";
  }
  Bench bench("load");
  ASSERT_NE(bench.zeusd().log().find("memory_locked=1"), std::string::npos) << bench.zeusd().log();
  auto client = bench.start_commander("client", {"--cruise", "3"});
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kEngaged, 15s)) << bench.zeusd().log();
  const auto before = lateness(bench.zeusd().log());
  // Every CPU busy and the page cache thrashed by a process allocating and touching memory.
  ChildProcess stress({stress_ng.string(), "--cpu", "2", "--vm", "1", "--vm-bytes", "512M",
                       "--timeout", "20s", "--metrics-brief"},
                      bench.dir() / "stress-ng.log");
  std::this_thread::sleep_for(20s);
  stress.signal(SIGINT);
  stress.wait(10s);
  std::this_thread::sleep_for(1s);  // one more status line after the load
  const std::string log = bench.zeusd().log();
  const auto after = lateness(log);
  ASSERT_TRUE(after.has_value()) << "no status line with the lateness figures\n" << log;
  std::printf(
      "step lateness since start under stress-ng --cpu 2 --vm 1: p50 %ld us, p99 %ld us, "
      "max %ld us, overruns %ld (before the load: p99 %ld us)\n",
      after->p50_us, after->p99_us, after->max_us, after->overruns, before ? before->p99_us : -1L);
  ::testing::Test::RecordProperty("late_p50_us", std::to_string(after->p50_us));
  ::testing::Test::RecordProperty("late_p99_us", std::to_string(after->p99_us));
  ::testing::Test::RecordProperty("late_max_us", std::to_string(after->max_us));
  EXPECT_EQ(log.find(" to=FAULT "), std::string::npos) << log;
  EXPECT_EQ(log.find(" to=SAFE_STOP "), std::string::npos) << log;
  EXPECT_LE(after->p99_us, 1000);
}

}  // namespace
}  // namespace zeus::itest
