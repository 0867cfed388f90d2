// zeusctl as a one-line chain against zeusd and zeus-vehicle-sim: steps repeat, the 50 Hz
// heartbeat carries the car across the gaps between steps (zeusd's command timeout is
// 100 ms), leaving or Ctrl-C while engaged disengages first, refusals say why.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>

#include "bench.hpp"

namespace zeus::zeusctl::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

// An operator's disengage (a command timeout would be event=command_timeout).
constexpr const char* kDisengagedByRequest = "from=ENGAGED to=SAFE_STOP event=disengage";

class ZeusctlChain : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* exe : {"zeusd", "zeus-vehicle-sim", "zeusctl"}) {
      if (itest::binary(exe).empty()) GTEST_SKIP() << exe << " is not built";
    }
    bench_ =
        std::make_unique<SimBench>(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  // At nice -10 like the bench's zeusd and simulator (nice(1) sets it before exec, so every
  // thread has it): a heartbeat starved for 100 ms by a loaded machine would be a safe stop.
  std::unique_ptr<itest::ChildProcess> zeusctl(std::vector<std::string> args) {
    args.insert(args.begin(), {"/usr/bin/nice", "-n", "-10", itest::binary("zeusctl").string(),
                               "--lease-ms", "500"});
    return std::make_unique<itest::ChildProcess>(args, bench_->dir() / "zeusctl.log",
                                                 std::vector<std::string>{bench_->domain_env()});
  }
  double steer_rad() { return bench_->sim_state()["steer_rad"]; }
  std::unique_ptr<SimBench> bench_;
};

TEST_F(ZeusctlChain, RepeatedStepsFollowEachOtherAndLeavingDisengages) {
  auto ctl = zeusctl({"arm", "engage", "steer", "5", "hold", "--for", "1.5", "steer", "0", "hold",
                      "--for", "1.5"});
  const double five_deg = 5.0 * M_PI / 180.0;
  EXPECT_TRUE(bench_->wait_for_sim(
      [&](const json& s) { return std::fabs(s["steer_rad"].get<double>() - five_deg) < 0.003; },
      10s))
      << steer_rad() << "\n"
      << ctl->log();
  EXPECT_TRUE(bench_->wait_for_sim(
      [](const json& s) { return std::fabs(s["steer_rad"].get<double>()) < 0.003; }, 10s))
      << steer_rad() << "\n"
      << ctl->log();
  EXPECT_EQ(ctl->exit_code(15s), 0) << ctl->log();
  const auto out = ctl->log();
  EXPECT_NE(out.find("steer: sent (steer 5.0 deg"), std::string::npos) << out;
  EXPECT_NE(out.find("steer: sent (steer 0.0 deg"), std::string::npos) << out;
  EXPECT_NE(out.find("leaving while engaged: disengage"), std::string::npos) << out;
  EXPECT_NE(out.find("disengage: accepted (state SAFE_STOP)"), std::string::npos) << out;
  // Engaged the whole time until the disengage: no command timeout between the steps.
  EXPECT_TRUE(bench_->zeusd().wait_for_log(kDisengagedByRequest, 5s)) << bench_->zeusd().log();
}

TEST_F(ZeusctlChain, CtrlCWhileEngagedDisengagesFirst) {
  auto ctl = zeusctl({"arm", "engage", "hold", "--for", "30"});
  ASSERT_TRUE(ctl->wait_for_log("hold: sending", 10s)) << ctl->log();
  ASSERT_TRUE(bench_->wait_for_mode(safety::Mode::kEngaged, 5s)) << bench_->zeusd().log();
  ctl->signal(SIGINT);
  EXPECT_EQ(ctl->exit_code(10s), 130) << ctl->log();
  EXPECT_NE(ctl->log().find("disengage: accepted (state SAFE_STOP)"), std::string::npos)
      << ctl->log();
  EXPECT_TRUE(bench_->zeusd().wait_for_log(kDisengagedByRequest, 5s)) << bench_->zeusd().log();
}

TEST_F(ZeusctlChain, RefusedShiftWhileMovingPrintsWhyAndExitsNonZero) {
  auto ctl = zeusctl({"arm", "engage", "gear", "D", "accel", "0.5", "hold", "--for", "2", "gear",
                      "R", "hold", "--for", "5"});
  EXPECT_EQ(ctl->exit_code(20s), 1) << ctl->log();
  const auto out = ctl->log();
  EXPECT_NE(out.find("gear: vehicle in D"), std::string::npos) << out;
  EXPECT_NE(out.find("gear: refused: the vehicle is still in D after 3 s"), std::string::npos)
      << out;
  EXPECT_EQ(out.find("hold: sending the manual command at 50 Hz for 5.0 s"), std::string::npos)
      << "the chain went on after a refusal:\n"
      << out;
  EXPECT_NE(out.find("disengage: accepted"), std::string::npos) << out;
  EXPECT_EQ(bench_->sim_state()["gear"], "drive");
}

TEST_F(ZeusctlChain, EngageWithoutArmIsRefusedWithZeusdsReason) {
  auto ctl = zeusctl({"engage"});
  EXPECT_EQ(ctl->exit_code(10s), 1) << ctl->log();
  EXPECT_NE(ctl->log().find("engage: refused: "), std::string::npos) << ctl->log();
  EXPECT_NE(ctl->log().find("(state STANDBY)"), std::string::npos) << ctl->log();
}

// gm_global_a has no gear command: zeusctl learns it from zeusd's status and says so at once,
// instead of asking and waiting for a shift that cannot come.
TEST(ZeusctlCapabilities, GearOnACarThatDoesNotShiftByWireIsRefusedAtOnce) {
  for (const char* exe : {"zeusd", "zeus-vehicle-sim", "zeusctl"}) {
    if (itest::binary(exe).empty()) GTEST_SKIP() << exe << " is not built";
  }
  const auto dbc =
      std::filesystem::path(ZEUS_SHARED_DATA) / "dbc/opendbc_gm/gm_global_a_powertrain.dbc";
  if (!std::filesystem::exists(dbc)) GTEST_SKIP() << "opendbc GM DBC not found at " << dbc;
  itest::BenchOptions options;
  options.profile = std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/profiles/gm_global_a.yaml";
  options.dbc = dbc;
  options.sim_args = {"--initial-gear", "drive"};  // put in Drive by hand, as on the car
  SimBench bench("GearOnACarThatDoesNotShiftByWireIsRefusedAtOnce", std::move(options));
  for (const std::vector<std::string>& chain :
       {std::vector<std::string>{"gear", "D"},
        std::vector<std::string>{"arm", "engage", "gear", "D", "hold", "--for", "1"}}) {
    std::vector<std::string> args = {itest::binary("zeusctl").string(), "--lease-ms", "500"};
    args.insert(args.end(), chain.begin(), chain.end());
    itest::ChildProcess ctl(args,
                            bench.dir() / ("zeusctl_" + std::to_string(chain.size()) + ".log"),
                            std::vector<std::string>{bench.domain_env()});
    EXPECT_EQ(ctl.exit_code(15s), 1) << ctl.log();
    const auto out = ctl.log();
    EXPECT_NE(out.find("gear: refused: the vehicle profile gm_global_a has no gear command: the "
                       "gear is not by wire"),
              std::string::npos)
        << out;
    EXPECT_EQ(out.find("still in"), std::string::npos) << out;  // not the 3 s wait for a shift
  }
}

}  // namespace
}  // namespace zeus::zeusctl::test
