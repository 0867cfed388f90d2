// zeusctl driven by hand as a user would, in two tmux panes (real terminals): `zeusctl shell`
// in one, typed into line by line, `zeusctl watch` in the other; against zeusd and
// zeus-vehicle-sim on this test's own vbus and DDS domain. The simulator's ground truth must
// follow each step, and the watch pane must show it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <optional>
#include <regex>

#include "bench.hpp"
#include "support.hpp"

namespace zeus::zeusctl::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

struct WatchedVehicle {
  double speed_mps = 0, steer_deg = 0;
  std::string gear;
  std::optional<safety::Mode> mode;
};

// The vehicle and supervisor lines of `zeusctl watch`.
std::optional<WatchedVehicle> parse_watch(const std::string& screen) {
  static const std::regex vehicle(
      R"(vehicle +speed (-?[0-9.]+) m/s +steering (-?[0-9.]+) deg \([^)]*\) +gear (\S+))");
  static const std::regex supervisor(R"(supervisor +([A-Z_]+) )");
  std::smatch v, s;
  if (!std::regex_search(screen, v, vehicle) || !std::regex_search(screen, s, supervisor)) {
    return std::nullopt;
  }
  return WatchedVehicle{std::stod(v[1]), std::stod(v[2]), v[3], safety::parse_mode(s[1].str())};
}

// At the bench's client priority (SCHED_FIFO where permitted, else nice -10; set before exec,
// so every thread has it): on a machine shared with builds, a heartbeat thread starved for
// 100 ms would let zeusd's command watchdog stop the car. The pane's shell prints zeusctl's
// exit status when it ends.
std::string zeusctl_command(const SimBench& bench, const std::string& args) {
  std::string prefix;
  for (const auto& word : itest::priority_prefix()) prefix += word + " ";
  return prefix + "env " + bench.domain_env() + " " + itest::binary("zeusctl").string() + " " +
         args + "; echo zeusctl-exit=$?";
}

TEST(ZeusctlByHand, TmuxShellDrivesTheSimulatedCarAndWatchShowsIt) {
  for (const char* exe : {"zeusd", "zeus-vehicle-sim", "zeusctl"}) {
    if (itest::binary(exe).empty()) GTEST_SKIP() << exe << " is not built";
  }
  if (!Tmux::installed()) GTEST_SKIP() << "tmux is not installed";
  SimBench bench("zeusctl_tmux");
  Tmux tmux("zeusctl-test-" + std::to_string(::getpid()));
  // A lenient liveliness lease: a heartbeat starved by a loaded machine must not end the
  // session (the command timeout still is zeusd's 100 ms).
  const auto driver = tmux.start(zeusctl_command(bench, "--name tmux-driver --lease-ms 500 shell"));
  const auto watch = tmux.split(zeusctl_command(bench, "watch --rate 10"));
  const auto sim = [&] { return bench.sim_state(); };
  const auto step = [&](const std::string& line, const std::string& expect) {
    tmux.type(driver, line);
    return tmux.wait_for(driver, expect, 10s);
  };
  ASSERT_TRUE(tmux.wait_for(driver, "zeusctl> ", 10s)) << tmux.capture(driver);

  ASSERT_TRUE(step("arm", "arm: accepted (state ARMED)")) << tmux.capture(driver);
  ASSERT_TRUE(step("engage", "engage: accepted (state ENGAGED)")) << tmux.capture(driver);
  ASSERT_TRUE(step("steer 5", "steer: sent (steer 5.0 deg")) << tmux.capture(driver);
  const double five_deg = 5.0 * M_PI / 180.0;
  EXPECT_TRUE(bench.wait_for_sim(
      [&](const json& s) { return std::fabs(s["steer_rad"].get<double>() - five_deg) < 0.003; },
      5s))
      << sim().dump();
  ASSERT_TRUE(step("gear D", "gear: vehicle in D")) << tmux.capture(driver);
  EXPECT_EQ(sim()["gear"], "drive");
  ASSERT_TRUE(step("accel 0.5", "accel: sent (steer 5.0 deg, accel 0.5 m/s^2, brake 0)"))
      << tmux.capture(driver);
  // Nothing more is typed: the shell's heartbeat keeps the command alive while it waits.
  ASSERT_TRUE(bench.wait_for_sim([](const json& s) { return s["speed_mps"] > 0.3; }, 10s))
      << sim().dump();
  const double first = sim()["speed_mps"];
  ASSERT_TRUE(bench.wait_for_sim([&](const json& s) { return s["speed_mps"] > first + 0.3; }, 10s))
      << "speed did not keep increasing from " << first << ": " << sim().dump();

  // The watch pane shows the same car: engaged, steering at 5 degrees, in D, moving.
  std::optional<WatchedVehicle> seen;
  EXPECT_TRUE(tmux.wait_for(
      watch,
      [&](const std::string& screen) {
        seen = parse_watch(screen);
        return seen && seen->mode == safety::Mode::kEngaged &&
               std::fabs(seen->steer_deg - 5.0) < 0.2 && seen->gear == "D" && seen->speed_mps > 0.3;
      },
      5s, false))
      << tmux.capture(watch, false);
  EXPECT_NE(tmux.capture(watch, false).find("commander   tmux-driver"), std::string::npos)
      << tmux.capture(watch, false);

  ASSERT_TRUE(step("estop", "estop: accepted (state SAFE_STOP)")) << tmux.capture(driver);
  EXPECT_TRUE(bench.wait_for_sim([](const json& s) { return s["standstill"] == true; }, 10s))
      << sim().dump();
  EXPECT_TRUE(tmux.wait_for(
      watch,
      [&](const std::string& screen) {
        seen = parse_watch(screen);
        // FAULT too: on an overloaded machine zeusd may latch a feedback-lag fault once the
        // car stands; what this checks is that the view shows the car stopped.
        return seen &&
               (seen->mode == safety::Mode::kSafeStop || seen->mode == safety::Mode::kStandby ||
                seen->mode == safety::Mode::kFault) &&
               seen->speed_mps == 0.0;
      },
      5s, false))
      << tmux.capture(watch, false);

  tmux.type(driver, "quit");
  EXPECT_TRUE(tmux.wait_for(driver, "zeusctl-exit=0", 10s)) << tmux.capture(driver);
}

}  // namespace
}  // namespace zeus::zeusctl::test
