// The bench's process hygiene, as a user meets it: `./zeus bench | head -3`, `| tee log` then
// Ctrl-C, the supervisor SIGKILLed, the world simulator dying, a port or domain already taken, two
// benches at once, an unknown flag. After each, no process the bench started may be left.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <thread>

#include "bench_run.hpp"
#include "support/child_process.hpp"
#include "zeus/bench/resources.hpp"
#include "zeus/interface/dds_config.hpp"
#include "zeus/testing/dds_domain.hpp"

namespace zeus::bench::test {
namespace {

using namespace std::chrono_literals;

bool built() {
  for (const char* exe : {"zeus-bench", "zeusd", "zeus-sim"}) {
    if (itest::binary(exe).empty()) return false;
  }
  return true;
}

#define SKIP_UNLESS_BUILT() \
  if (!built()) GTEST_SKIP() << "zeus-bench, zeusd or zeus-sim is not built"

// A light bench (no client) on this test's own domain, headless: a status line per second.
std::vector<std::string> light(const testing::DdsDomainLease& domain,
                               std::vector<std::string> more = {}) {
  std::vector<std::string> args{
      "--headless", "--client", "none", "--domain", std::to_string(domain.id()),
      "--duration", "120"};
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// zeusd and the world simulator started; the status view's first line printed.
void expect_up(BenchRun& bench) {
  ASSERT_TRUE(bench.read_until("\nt=", 30s)) << bench.output() << bench.stderr_text();
  const auto kids = bench.children();
  ASSERT_EQ(kids.size(), 2u) << bench.session_log();
}

// "stopped zeusd" comes before the world simulator's "stopped".
void expect_zeusd_stopped_first(const std::string& log) {
  const auto zeusd = log.find("stopped zeusd");
  ASSERT_NE(zeusd, std::string::npos) << log;
  const auto at = log.find("stopped zeus-sim");
  EXPECT_NE(at, std::string::npos) << log;
  EXPECT_GT(at, zeusd) << log;
}

TEST(BenchHygiene, AClosedPipeStopsTheBenchAndEveryChild) {  // ./zeus bench | head -3
  SKIP_UNLESS_BUILT();
  const testing::DdsDomainLease domain;
  BenchRun bench(light(domain), itest::test_dir("bench_closed_pipe"));
  expect_up(bench);
  const auto kids = bench.children();
  bench.close_stdout();
  const auto status = bench.wait(60s);
  ASSERT_TRUE(status.has_value()) << bench.session_log();
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << *status << "\n"
                                                               << bench.session_log();
  EXPECT_NE(bench.session_log().find("stdout was closed"), std::string::npos)
      << bench.session_log();
  expect_zeusd_stopped_first(bench.session_log());
  const auto left = survivors(kids, 5s);
  EXPECT_TRUE(left.empty()) << left.front();
}

TEST(BenchHygiene, CtrlCThroughAPipeLeavesNoProcess) {  // ./zeus bench | tee log, then Ctrl-C
  SKIP_UNLESS_BUILT();
  const testing::DdsDomainLease domain;
  BenchRun bench(light(domain), itest::test_dir("bench_ctrl_c_pipe"));
  expect_up(bench);
  const auto kids = bench.children();
  // Ctrl-C reaches the whole foreground job: tee dies (the pipe closes) and the bench gets INT.
  bench.close_stdout();
  bench.signal(SIGINT);
  const auto status = bench.wait(60s);
  ASSERT_TRUE(status.has_value()) << bench.session_log();
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << *status << "\n"
                                                               << bench.session_log();
  expect_zeusd_stopped_first(bench.session_log());
  EXPECT_NE(bench.session_log().find("summary:"), std::string::npos) << bench.session_log();
  const auto left = survivors(kids, 5s);
  EXPECT_TRUE(left.empty()) << left.front();
}

TEST(BenchHygiene, HangupAndTermStopInOrderToo) {
  SKIP_UNLESS_BUILT();
  for (int sig : {SIGHUP, SIGTERM}) {
    const testing::DdsDomainLease domain;
    BenchRun bench(light(domain), itest::test_dir("bench_hup_term"));
    expect_up(bench);
    const auto kids = bench.children();
    bench.signal(sig);
    const auto status = bench.wait(60s);
    ASSERT_TRUE(status.has_value()) << bench.session_log();
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << sigabbrev_np(sig);
    EXPECT_NE(bench.session_log().find(std::string("SIG") + sigabbrev_np(sig)), std::string::npos)
        << bench.session_log();
    expect_zeusd_stopped_first(bench.session_log());
    const auto left = survivors(kids, 5s);
    EXPECT_TRUE(left.empty()) << sigabbrev_np(sig) << ": " << left.front();
  }
}

TEST(BenchHygiene, SigkillOfTheSupervisorLeavesNoProcess) {
  SKIP_UNLESS_BUILT();
  const testing::DdsDomainLease domain;
  BenchRun bench(light(domain), itest::test_dir("bench_sigkill"));
  expect_up(bench);
  const auto kids = bench.children();
  for (const auto& [name, pid] : kids) ASSERT_TRUE(alive(pid)) << name;
  bench.signal(SIGKILL);
  ASSERT_TRUE(bench.wait(5s).has_value());
  // The kernel's PR_SET_PDEATHSIG sends each child SIGTERM; zeusd may take a moment to exit.
  const auto left = survivors(kids, 30s);
  EXPECT_TRUE(left.empty()) << left.front();
}

TEST(BenchHygiene, ACrashOfTheSupervisorStopsItsChildrenFirst) {
  SKIP_UNLESS_BUILT();
  const testing::DdsDomainLease domain;
  BenchRun bench(light(domain), itest::test_dir("bench_crash"));
  expect_up(bench);
  const auto kids = bench.children();
  bench.signal(SIGSEGV);  // as a crash would raise it
  const auto status = bench.wait(60s);
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(WIFSIGNALED(*status) && WTERMSIG(*status) == SIGSEGV) << *status;
  EXPECT_NE(bench.stderr_text().find("the bench supervisor crashed; stopping its children"),
            std::string::npos)
      << bench.stderr_text();
  // The handler has stopped and reaped them before the crash went on: nothing is left at once.
  const auto left = survivors(kids, 1s);
  EXPECT_TRUE(left.empty()) << left.front();
}

TEST(BenchHygiene, AChildThatDiesIsReportedByNameAndTheBenchStops) {
  SKIP_UNLESS_BUILT();
  const testing::DdsDomainLease domain;
  BenchRun bench(light(domain), itest::test_dir("bench_child_dies"));
  expect_up(bench);
  const auto kids = bench.children();
  pid_t sim = -1;
  for (const auto& [name, pid] : kids) {
    if (name == "zeus-sim") sim = pid;
  }
  ASSERT_GT(sim, 0) << bench.session_log();
  ::kill(sim, SIGKILL);
  const auto status = bench.wait(60s);
  ASSERT_TRUE(status.has_value()) << bench.session_log();
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 1) << *status;
  const auto log = bench.session_log();
  EXPECT_NE(log.find("zeus-sim exited unexpectedly (killed by SIGKILL); the last lines of"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("died                     zeus-sim killed by SIGKILL"), std::string::npos)
      << log;
  const auto left = survivors(kids, 5s);
  EXPECT_TRUE(left.empty()) << left.front();
}

TEST(BenchHygiene, ATakenPortIsReportedBeforeAnythingStarts) {
  SKIP_UNLESS_BUILT();
  const testing::DdsDomainLease domain;
  // Someone listens on the port the simulated GNSS would take.
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::uint16_t base = 0;
  for (int attempt = 0; attempt < 50 && base == 0; ++attempt) {
    const auto port = free_port(Proto::kTcp);
    sa.sin_port = htons(port);
    if (port < 65000 && ::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa) == 0) base = port;
  }
  ASSERT_NE(base, 0);
  ASSERT_EQ(::listen(fd, 1), 0);
  BenchRun bench(light(domain, {"--port-base", std::to_string(base)}),
                 itest::test_dir("bench_taken_port"));
  const auto status = bench.wait(30s);
  ::close(fd);
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 1) << *status;
  bench.read_until("\n", 1s);
  EXPECT_NE(
      bench.output().find("port " + std::to_string(base) + " for the simulated GNSS (--port-base " +
                          std::to_string(base) + ") is taken"),
      std::string::npos)
      << bench.output();
  EXPECT_TRUE(bench.children().empty()) << bench.session_log();
}

TEST(BenchHygiene, ADomainWithAnotherParticipantIsRefusedByName) {
  SKIP_UNLESS_BUILT();
  const testing::DdsDomainLease domain;
  const auto participant = interface::create_participant({domain.id(), {}, {}});
  BenchRun bench(light(domain), itest::test_dir("bench_taken_domain"));
  const auto status = bench.wait(30s);
  dds_delete(participant);
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 1) << *status;
  bench.read_until("\n", 1s);
  EXPECT_NE(
      bench.output().find("DDS domain " + std::to_string(domain.id()) + " is in use on this host"),
      std::string::npos)
      << bench.output();
  EXPECT_TRUE(bench.children().empty());
}

TEST(BenchHygiene, TwoBenchesSideBySideEachGetTheirOwnDomainAndPorts) {
  SKIP_UNLESS_BUILT();
  const std::vector<std::string> args{"--headless", "--client", "none", "--duration", "12"};
  BenchRun first(args, itest::test_dir("bench_side_by_side_1"));
  ASSERT_TRUE(first.read_until("\nt=", 30s)) << first.output();
  BenchRun second(args, itest::test_dir("bench_side_by_side_2"));
  ASSERT_TRUE(second.read_until("\nt=", 30s)) << second.output();
  const auto domain_of = [](const std::string& out) {
    const auto at = out.find("DDS domain ");
    return at == std::string::npos ? std::string("?")
                                   : out.substr(at + 11, out.find(' ', at + 11) - at - 11);
  };
  EXPECT_NE(domain_of(first.output()), domain_of(second.output()))
      << first.output() << second.output();
  const auto a = first.wait(60s), b = second.wait(60s);
  ASSERT_TRUE(a && b);
  EXPECT_TRUE(WIFEXITED(*a) && WEXITSTATUS(*a) == 0) << first.session_log();
  EXPECT_TRUE(WIFEXITED(*b) && WEXITSTATUS(*b) == 0) << second.session_log();
  for (const auto* bench : {&first, &second}) {
    const auto log = bench->session_log();
    EXPECT_EQ(log.find("exited unexpectedly"), std::string::npos) << log;
    // Each bench's zeusd heard its own world's GNSS, and its judge answered.
    EXPECT_NE(log.find("gnss="), std::string::npos) << log;
    EXPECT_NE(log.find("judge: lane_crossings="), std::string::npos) << log;
  }
}

TEST(BenchHygiene, AnUnknownFlagIsRefusedBeforeAnythingStarts) {
  SKIP_UNLESS_BUILT();
  BenchRun bench({"--headless", "--bogus"}, itest::test_dir("bench_unknown_flag"));
  const auto status = bench.wait(10s);
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 2) << *status;
  EXPECT_NE(bench.stderr_text().find("zeus-bench: unknown argument '--bogus'"), std::string::npos)
      << bench.stderr_text();
  bench.read_until("\n", 1s);
  EXPECT_TRUE(bench.output().empty()) << bench.output();  // no session was begun
}

}  // namespace
}  // namespace zeus::bench::test
