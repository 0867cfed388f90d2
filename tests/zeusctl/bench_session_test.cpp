// `./zeus bench` as a user runs it, stopped by itself (ZEUS_BENCH_SECONDS) as CI does: the
// vehicle and sensor simulators, zeusd with its drivers, and the autonomy client, which must
// engage, finish its 20 s sine and exit 0; then the session stops zeusd and the simulators in
// order and exits 0.
#include <gtest/gtest.h>
#include <signal.h>

#include <string>

#include "bench.hpp"
#include "zeus/testing/dds_domain.hpp"

namespace zeus::zeusctl::test {
namespace {

using namespace std::chrono_literals;

// Stops the session the way Ctrl-C does (it then stops its children) if a check fails early;
// killing the script outright would orphan zeusd and the simulators.
struct StopOnExit {
  itest::ChildProcess& session;
  ~StopOnExit() {
    if (session.running()) {
      session.signal(SIGTERM);
      session.wait(40s);
    }
  }
};

TEST(BenchSession, RunsTheBenchWithTheAutonomyClientAndStopsInOrder) {
  for (const char* exe : {"zeusd", "zeus-vehicle-sim", "zeus-gnss-sim", "zeus-lidar-sim",
                          "zeus-camera-sim", "zeusctl", "zeus-example-sine"}) {
    if (itest::binary(exe).empty()) GTEST_SKIP() << exe << " is not built";
  }
  const zeus::testing::DdsDomainLease domain;
  const auto dir = itest::test_dir("bench_session");
  const auto build = itest::binary("zeusd").parent_path().parent_path();
  // Ports base..base+3 of this test's own; the domain lease makes them exclusive too.
  const auto port_base = 41000 + 4 * domain.id();
  itest::ChildProcess session(
      {"/bin/bash", std::string(ZEUS_SOURCE_DIR) + "/tests/bench/bench_session.sh", build.string()},
      dir / "session.log",
      {"ZEUS_DDS_DOMAIN=" + std::to_string(domain.id()), "ZEUS_BENCH_SECONDS=30",
       "ZEUS_BENCH_BUS=" + itest::unique_bus_name("bench_session"),
       "ZEUS_BENCH_PORT_BASE=" + std::to_string(port_base),
       "ZEUS_BENCH_RECORD=" + (dir / "bus.log").string()});
  StopOnExit stop{session};

  // The status view (zeusd's log, as there is no terminal) shows the client taking the car.
  EXPECT_TRUE(session.wait_for_log(" to=ENGAGED ", 20s)) << session.log();
  EXPECT_TRUE(session.wait_for_log("autonomy client finished (exit 0", 30s)) << session.log();
  const auto code = session.exit_code(30s);
  ASSERT_TRUE(code.has_value()) << session.log();
  EXPECT_EQ(*code, 0) << session.log();
  const std::string log = session.log();
  for (const char* name : {"zeusd", "vehicle-sim", "gnss-sim", "lidar-sim", "camera-sim"}) {
    EXPECT_NE(log.find(std::string("stopped ") + name + " (exit 0)"), std::string::npos)
        << name << "\n"
        << log;
  }
  EXPECT_EQ(log.find("exited unexpectedly"), std::string::npos) << log;
  EXPECT_EQ(log.find("exited at start-up"), std::string::npos) << log;
  // Every frame zeusd sent in the session inside the envelope (the independent checker).
  const auto violations = itest::envelope_violations(
      dir / "bus.log", std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/profiles/zeus_dbw.yaml");
  std::string text;
  for (std::size_t i = 0; i < violations.size() && i < 20; ++i) text += violations[i] + "\n";
  EXPECT_TRUE(violations.empty()) << violations.size() << " envelope violation(s):\n" << text;
}

}  // namespace
}  // namespace zeus::zeusctl::test
