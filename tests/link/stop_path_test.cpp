// An e-stop cannot be delayed, lost or faked by another process: real zeusd and
// zeus-vehicle-sim on a per-test vbus and DDS domain (tests/integration's Bench), real zeusctl
// processes, and hostile participants in their own processes (link_forger, link_legacy_names).
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "support/bench.hpp"
#include "zeus/client/client.hpp"

namespace zeus::itest {
namespace {

using namespace std::chrono_literals;

std::filesystem::path tests_binary(const std::string& name) {
  const std::filesystem::path path = std::filesystem::path(ZEUS_BINARY_DIR) / "tests" / name;
  return std::filesystem::exists(path) ? path : std::filesystem::path();
}

std::string missing() {
  std::string out = Bench::missing_binaries();
  for (const char* name : {"zeusctl"}) {
    if (binary(name).empty()) out += std::string(out.empty() ? "" : ", ") + name;
  }
  for (const char* name : {"link_forger", "link_legacy_names"}) {
    if (tests_binary(name).empty()) out += std::string(out.empty() ? "" : ", ") + name;
  }
  return out;
}

// Resident set of a process, from /proc (kB).
long rss_kb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      long kb = 0;
      in >> kb;
      return kb;
    }
    in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return -1;
}

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// The `overruns=` of zeusd's newest status line (its own deadline monitor), -1 if none yet.
long last_overruns(const std::string& zeusd_log) {
  static const std::regex overruns(R"( overruns=(\d+) )");
  long last = -1;
  std::istringstream in(zeusd_log);
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (line.find(" status mode=") != std::string::npos && std::regex_search(line, m, overruns)) {
      last = std::stol(m[1]);
    }
  }
  return last;
}

class StopPath : public ::testing::Test {
 protected:
  void start(const std::string& name, BenchOptions options = {}) {
    bench_ = std::make_unique<Bench>(name, std::move(options));
  }
  std::filesystem::path socket() const { return bench_->dir() / "zeusd.sock"; }
  // A process on the test's domain; its output goes to dir()/<log>.log.
  std::unique_ptr<ChildProcess> spawn(std::vector<std::string> argv, const std::string& log) {
    return std::make_unique<ChildProcess>(std::move(argv), bench_->dir() / (log + ".log"),
                                          std::vector<std::string>{bench_->domain_env()});
  }
  std::unique_ptr<ChildProcess> forger(std::vector<std::string> args, const std::string& log) {
    args.insert(args.begin(), tests_binary("link_forger").string());
    return spawn(std::move(args), log);
  }
  // zeusctl at nice -10 like the bench's zeusd (a starved heartbeat would be a safe stop).
  std::unique_ptr<ChildProcess> zeusctl(std::vector<std::string> args, const std::string& log) {
    args.insert(args.begin(), {"/usr/bin/nice", "-n", "-10", binary("zeusctl").string()});
    return spawn(std::move(args), log);
  }
  void engage_commander() {
    commander_ = bench_->start_commander("holder", {"--pattern", "hold", "--accel", "0.2"});
    ASSERT_TRUE(bench_->wait_for_mode(safety::Mode::kEngaged, 15s)) << bench_->zeusd().log();
  }
  std::unique_ptr<Bench> bench_;
  std::unique_ptr<ChildProcess> commander_;
};

// A raw writer floods `disarm` at 10 k/s with unique ids (no lease needed for a stop request);
// the operator's `zeusctl estop` still gets its answer within zeusctl's normal 2 s and the car
// safe-stops, once; zeusd's memory does not grow with the flood.
TEST_F(StopPath, EstopIsAnsweredThroughAFloodOfDisarmRequests) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  start("stop_flood");
  engage_commander();
  const long rss_before = rss_kb(bench_->zeusd().pid());
  auto flood = forger({"flood", "--kind", "disarm", "--rate", "10000", "--seconds", "3"}, "flood");
  ASSERT_TRUE(flood->wait_for_log("FLOODING", 10s)) << flood->log();
  std::this_thread::sleep_for(500ms);
  auto ctl = zeusctl({"--name", "operator", "estop"}, "zeusctl");
  const auto rc = ctl->exit_code(10s);
  EXPECT_EQ(rc, 0) << ctl->log();
  EXPECT_NE(ctl->log().find("estop: accepted (state SAFE_STOP)"), std::string::npos) << ctl->log();
  EXPECT_TRUE(bench_->wait_for_mode(safety::Mode::kSafeStop, 1s)) << bench_->zeusd().log();
  ASSERT_TRUE(flood->wait_for_log("DONE", 10s)) << flood->log();
  const long rss_after = rss_kb(bench_->zeusd().pid());
  EXPECT_LT(rss_after - rss_before, 8 * 1024)
      << "zeusd RSS " << rss_before << " -> " << rss_after << " kB during the flood";
  // The estop ran once (a reply evicted from the cache made resends run it again).
  std::this_thread::sleep_for(1s);
  EXPECT_EQ(count(bench_->zeusd().log(), "request_accepted request=estop"), 1u)
      << bench_->zeusd().log().substr(0, 20000);
}

// A participant that answers every request "accepted, SAFE_STOP" (even before it is asked) and
// publishes a forged status: a zeusctl bound to zeusd ignores it and says another writer is
// there. The forger starts after zeusctl bound (the first supervisor it saw).
TEST_F(StopPath, ForgedRepliesAndStatusFromAnotherParticipantAreIgnored) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  start("stop_forged");
  auto ctl = zeusctl(
      {"--name", "operator", "status", "watch", "--rate", "2", "--count", "12", "status", "estop"},
      "zeusctl");
  ASSERT_TRUE(ctl->wait_for_log("supervisor  STANDBY", 10s)) << ctl->log();
  auto forge = forger({"forge", "--mode", "SAFE_STOP", "--hz", "500"}, "forge");
  ASSERT_TRUE(forge->wait_for_log("FORGING", 10s)) << forge->log();
  EXPECT_EQ(ctl->exit_code(20s), 0) << ctl->log();
  const std::string out = ctl->log();
  // zeusd in STANDBY takes an estop to FAULT; the forger would have said SAFE_STOP.
  EXPECT_NE(out.find("estop: accepted (state FAULT)"), std::string::npos) << out;
  EXPECT_EQ(out.find("SAFE_STOP"), std::string::npos) << out;
  EXPECT_EQ(out.find("forger"), std::string::npos) << out;
  EXPECT_NE(out.find("warning: another participant"), std::string::npos) << out;
  EXPECT_TRUE(bench_->wait_for_mode(safety::Mode::kFault, 2s)) << bench_->zeusd().log();
}

// Same forger, started first: a zeusctl that asks zeusd's local socket for its GUID binds to
// zeusd, not to whichever status it happened to see first.
TEST_F(StopPath, ZeusctlBindsToTheSupervisorNamedByTheLocalSocket) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  start("stop_pinned");
  auto forge = forger({"forge", "--mode", "SAFE_STOP", "--hz", "500"}, "forge");
  ASSERT_TRUE(forge->wait_for_log("FORGING", 10s)) << forge->log();
  // watch: a few refreshes, so the forger (there first) has been discovered when zeusctl warns.
  auto ctl = zeusctl(
      {"--socket", socket().string(), "status", "watch", "--rate", "4", "--count", "4", "estop"},
      "zeusctl");
  EXPECT_EQ(ctl->exit_code(20s), 0) << ctl->log();
  const std::string out = ctl->log();
  EXPECT_NE(out.find("supervisor  STANDBY"), std::string::npos) << out;
  EXPECT_NE(out.find("estop: accepted (state FAULT)"), std::string::npos) << out;
  EXPECT_EQ(out.find("SAFE_STOP"), std::string::npos) << out;
  EXPECT_NE(out.find("warning: another participant"), std::string::npos) << out;
}

// 40 more participants on the host's domain (each in its own process, so each takes a
// participant index) still leave room for the operator's zeusctl to find zeusd.
TEST_F(StopPath, ManyParticipantsLeaveRoomForTheOperator) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  start("stop_crowd");
  std::vector<std::unique_ptr<ChildProcess>> crowd;
  for (int i = 0; i < 40; ++i) {
    crowd.push_back(forger({"idle"}, "idle" + std::to_string(i)));
  }
  for (auto& p : crowd) {
    EXPECT_TRUE(p->wait_for_log("READY", 20s)) << p->log();
  }
  // What is checked is room (a participant index and a port for zeusctl), not how fast 42
  // participants discover each other on a loaded machine: zeusctl may wait up to 10 s.
  auto ctl = zeusctl({"--timeout-ms", "10000", "status"}, "zeusctl");
  EXPECT_EQ(ctl->exit_code(20s), 0) << ctl->log();
  EXPECT_NE(ctl->log().find("supervisor  STANDBY"), std::string::npos) << ctl->log();
  for (auto& p : crowd) p->signal(SIGTERM);
}

// The stop path that needs no DDS: zeusctl on a domain nobody serves (so DDS cannot reach
// zeusd) stops the engaged car through zeusd's local socket; zeusd logs who asked.
TEST_F(StopPath, LocalEstopStopsTheCarWithoutDds) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  start("stop_local");
  engage_commander();
  auto ctl =
      zeusctl({"--domain", "230", "estop", "--local", "--socket", socket().string()}, "zeusctl");
  EXPECT_EQ(ctl->exit_code(10s), 0) << ctl->log();
  EXPECT_NE(ctl->log().find("estop: accepted (state SAFE_STOP)"), std::string::npos) << ctl->log();
  EXPECT_TRUE(bench_->wait_for_mode(safety::Mode::kSafeStop, 1s)) << bench_->zeusd().log();
  const std::string log = bench_->zeusd().log();
  EXPECT_TRUE(std::regex_search(log, std::regex(R"(local_request request=estop pid=\d+ uid=\d+)")))
      << log;
}

// Reset out of FAULT needs the operator: a participant without the lease is refused with a
// reason; the local socket (an operator on the machine) may.
TEST_F(StopPath, ResetNeedsTheCommandersLeaseOrTheLocalOperator) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  start("stop_reset");
  auto estop = zeusctl({"estop"}, "estop");  // STANDBY -> FAULT (blocks arming)
  ASSERT_EQ(estop->exit_code(10s), 0) << estop->log();
  ASSERT_TRUE(bench_->wait_for_mode(safety::Mode::kFault, 2s)) << bench_->zeusd().log();
  auto stranger = zeusctl({"--name", "stranger", "reset"}, "stranger");
  EXPECT_EQ(stranger->exit_code(10s), 1) << stranger->log();
  EXPECT_NE(stranger->log().find("reset: refused: reset needs the commander's lease"),
            std::string::npos)
      << stranger->log();
  auto local = zeusctl({"reset", "--local", "--socket", socket().string()}, "local");
  EXPECT_EQ(local->exit_code(10s), 0) << local->log();
  EXPECT_NE(local->log().find("reset: accepted (state STANDBY)"), std::string::npos)
      << local->log();
}

// Hostile commander names: five 10 MB names (written with the old unbounded type) and a name
// with a newline. No forged log line, no 10 MB line, no missed deadlines, the commander keeps
// driving, and zeusd's memory stays bounded.
TEST_F(StopPath, HostileNamesForgeNoLogLineAndDoNotStallTheLoop) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  start("stop_names");
  engage_commander();
  ASSERT_TRUE(bench_->zeusd().wait_for_log(
      [](const std::string& log) { return last_overruns(log) >= 0; }, 5s));
  const long overruns_before = last_overruns(bench_->zeusd().log());
  const long rss_before = rss_kb(bench_->zeusd().pid());
  auto big = spawn({tests_binary("link_legacy_names").string(), "10000000", "5"}, "legacy_names");
  ASSERT_TRUE(big->wait_for_log("DONE", 30s)) << big->log();
  auto newline = forger({"name", "--kind", "disarm", "--count", "3", "--text",
                         "x\\nFORGED transition from=ENGAGED to=STANDBY event=driver_override"},
                        "newline");
  ASSERT_TRUE(newline->wait_for_log("DONE", 10s)) << newline->log();
  std::this_thread::sleep_for(1500ms);  // three status periods
  const std::string log = bench_->zeusd().log();
  std::istringstream lines(log);
  std::string line;
  std::size_t longest = 0;
  while (std::getline(lines, line)) {
    EXPECT_FALSE(line.starts_with("FORGED")) << "a forged log line: " << line;
    longest = std::max(longest, line.size());
  }
  EXPECT_LT(longest, 4096u) << "a log line of " << longest << " bytes";
  // The 10 MB names never reached zeusd's code: the bounded type drops them unread.
  EXPECT_EQ(log.find("(10000000 bytes)"), std::string::npos) << "a 10 MB name was read";
  EXPECT_EQ(log.find(" to=SAFE_STOP "), std::string::npos) << "the commander was stopped";
  EXPECT_LE(last_overruns(log) - overruns_before, 2) << "deadline overruns while receiving";
  EXPECT_LT(rss_kb(bench_->zeusd().pid()) - rss_before, 64 * 1024) << "zeusd RSS grew";
}

// Commands are per lease: client B arms and engages 10 ms after client A disarmed, without a
// command of its own; A's last command (fresh, but A's) must not let B engage.
TEST_F(StopPath, EngageNeedsACommandOfTheLeaseInForce) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  start("stop_lease");
  client::ClientConfig config;
  config.dds.domain_id = bench_->domain();
  config.name = "client-a";
  client::Client a(config);
  config.name = "client-b";
  client::Client b(config);
  ASSERT_TRUE(a.wait_for_daemon(10s) && b.wait_for_daemon(10s));
  ASSERT_TRUE(a.arm().accepted) << bench_->zeusd().log();
  client::Command steer;
  steer.steer_rad = 0.5;
  steer.accel_mps2 = 0.0;
  steer.brake_fraction = 0.6;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(a.send(steer));
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(a.disarm().accepted);
  std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(b.arm().accepted) << bench_->zeusd().log();
  const auto engaged = b.engage();
  EXPECT_FALSE(engaged.accepted) << "B engaged on A's command\n" << bench_->zeusd().log();
  EXPECT_NE(engaged.reason.find("command"), std::string::npos) << engaged.reason;
}

}  // namespace
}  // namespace zeus::itest
