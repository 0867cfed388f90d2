// Deadlines under load: zeusd with control.realtime_priority (SCHED_FIFO control and DDS
// receive threads, memory locked, stack pre-faulted) keeps its 10 ms period while stress-ng
// loads two CPUs and thrashes memory beside it, with a client streaming and the car engaged.
// Reports step lateness p50/p99/max from zeusd's own status line; asserts no FAULT, no safe
// stop and p99 <= 1 ms (or the machine's own p99, measured by a probe thread at zeusd's
// priority in the same run, where that is worse). A run in which the probe itself stalled
// longer than two periods measured the machine, not zeusd: the test says so and skips.
// Label `load` (run alone: it loads the whole machine); its figures describe the machine it
// ran on, not a record.
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdio>
#include <optional>
#include <regex>
#include <sstream>
#include <thread>

#include "support/bench.hpp"
#include "support/jitter_probe.hpp"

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

// zeusd's log lines that say why the mode changed: transitions, faults, warnings, errors.
std::string mode_story(const std::string& zeusd_log) {
  std::istringstream in(zeusd_log);
  std::string text, story;
  while (std::getline(in, text)) {
    if (text.find(" transition ") != std::string::npos ||
        text.find(" error ") != std::string::npos || text.find(" warning ") != std::string::npos) {
      story += text + "\n";
    }
  }
  return story;
}

// The longest pause between two commands the client logged as sent, and when it ended.
std::string longest_send_gap(const std::filesystem::path& command_log) {
  const std::regex line(R"(^sent seq=\d+ wall_ns=(\d+))");
  std::istringstream in(read_file(command_log));
  std::string text;
  long long previous = 0, gap = 0, gap_end = 0;
  while (std::getline(in, text)) {
    std::smatch m;
    if (!std::regex_search(text, m, line)) continue;
    const long long wall = std::stoll(m[1]);
    if (previous != 0 && wall - previous > gap) {
      gap = wall - previous;
      gap_end = wall;
    }
    previous = wall;
  }
  char text_out[160];
  std::snprintf(text_out, sizeof text_out,
                "the client's longest pause between commands: %lld us, ending at %lld.%06lld s",
                gap / 1000, gap_end / 1'000'000'000, gap_end % 1'000'000'000 / 1000);
  return text_out;
}

// A probe stall this long (two of zeusd's periods) stalls every process on the machine: zeusd's
// reaction to it is right, and the run says nothing about zeusd's own deadlines.
constexpr std::int64_t kMachineStallUs = 20'000;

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
  JitterProbe probe(kZeusdRealtimePriority);
  // Every CPU busy and the page cache thrashed by a process allocating and touching memory.
  ChildProcess stress({stress_ng.string(), "--cpu", "2", "--vm", "1", "--vm-bytes", "512M",
                       "--timeout", "20s", "--metrics-brief"},
                      bench.dir() / "stress-ng.log");
  std::this_thread::sleep_for(20s);
  stress.signal(SIGINT);
  stress.wait(10s);
  std::this_thread::sleep_for(1s);  // one more status line after the load
  const auto machine = probe.stop();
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
  std::printf("the machine beside it (probe at SCHED_FIFO %d%s): %s\n", kZeusdRealtimePriority,
              probe.realtime() ? "" : ", not permitted: normal scheduling",
              JitterProbe::describe(machine).c_str());
  const bool left_engaged = log.find(" to=FAULT ") == std::string::npos &&
                            log.find(" to=SAFE_STOP ") == std::string::npos;
  const std::string story = mode_story(log) + longest_send_gap(bench.command_log("client")) +
                            "\nthe machine: " + JitterProbe::describe(machine) +
                            "\nsimulator log:\n" + bench.sim().log();
  if (!left_engaged && machine.max_us >= kMachineStallUs) {
    GTEST_SKIP() << "the whole machine stalled " << machine.max_us / 1000
                 << " ms (a SCHED_FIFO probe beside zeusd missed its 1 ms wake-ups as long): "
                    "zeusd's safe stop was the right reaction and this run measured the machine, "
                    "not zeusd\n"
                 << story;
  }
  EXPECT_TRUE(left_engaged) << "zeusd left ENGAGED under load while the machine itself kept "
                               "its 1 ms wake-ups within "
                            << machine.max_us << " us:\n"
                            << story;
  EXPECT_LE(after->p99_us, std::max<std::int64_t>(1000, machine.p99_us)) << story;
}

}  // namespace
}  // namespace zeus::itest
