// The client example against zeusd and zeus-vehicle-sim: it must shift the simulated car into
// D and drive, not engage and steer while the car stays in P: a brake under the profile's
// brake_hold_decel (1.5 m/s^2; 0.3 x 4 m/s^2 is) never lets zeusd's gear rule (standstill and
// brake held) pass the shift, and the example must check the gear it gets.
#include <gtest/gtest.h>
#include <signal.h>

#include "bench.hpp"

namespace zeus::zeusctl::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

TEST(ClientExample, SineShiftsToDriveAtStandstillAndDrives) {
  for (const char* exe : {"zeusd", "zeus-vehicle-sim", "zeus-example-sine"}) {
    if (itest::binary(exe).empty()) GTEST_SKIP() << exe << " is not built";
  }
  SimBench bench("example_sine");
  // At the bench's client priority (SCHED_FIFO where permitted, else nice -10; set before exec,
  // so every thread has it): its 50 Hz commands must not starve on a machine shared with builds.
  std::vector<std::string> argv = itest::priority_prefix();
  argv.push_back(itest::binary("zeus-example-sine").string());
  itest::ChildProcess sine(argv, bench.dir() / "sine.log", {bench.domain_env()});
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kEngaged, 10s))
      << sine.log() << bench.zeusd().log();
  // The shift takes ~0.2 s (brake ramp to the hold level, one 50 ms gear frame, the report);
  // the bound leaves room for a loaded machine.
  EXPECT_TRUE(bench.wait_for_sim([](const json& s) { return s["gear"] == "drive"; }, 2s))
      << bench.sim_state().dump() << "\n"
      << sine.log();
  EXPECT_TRUE(bench.wait_for_sim([](const json& s) { return s["speed_mps"] > 0.3; }, 10s))
      << bench.sim_state().dump() << "\n"
      << sine.log();
  EXPECT_TRUE(sine.running()) << sine.log();
  sine.signal(SIGTERM);  // zeusd's command watchdog then stops the car
  EXPECT_TRUE(bench.wait_for_mode(safety::Mode::kSafeStop, 5s)) << bench.zeusd().log();
}

}  // namespace
}  // namespace zeus::zeusctl::test
