// zeusd's view of its bus, on vbus with real processes: another sender of zeusd's own
// command ids (injected, forged, replayed) faults at once; feedback that waited in the queue
// while zeusd stalled is judged by its receive stamp; the CAN controller state reaches the
// core; the simulated ECU releases on zeusd's EnableRequest=0. tests/vm repeats the CAN ones on
// the kernel's vcan.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <thread>

#include "support/bench.hpp"
#include "support/can_injector.hpp"

namespace zeus::itest {
namespace {

using namespace std::chrono_literals;

// The first "faults ..." line zeusd logged: what it detected first.
std::string first_faults_line(const std::string& log) {
  const auto at = log.find("faults ");
  if (at == std::string::npos) return {};
  return log.substr(at, log.find('\n', at) - at);
}

std::unique_ptr<ChildProcess> drive(Bench& bench, const std::string& name, double speed_mps) {
  auto commander = bench.start_commander(name);
  EXPECT_TRUE(bench.wait_for_mode(safety::Mode::kEngaged, 15s))
      << bench.zeusd().log() << commander->log() << read_file(bench.command_log(name));
  EXPECT_TRUE(
      bench.wait_for_sim([&](const auto& s) { return s.value("speed_mps", 0.0) > speed_mps; }, 15s))
      << bench.control().state().dump();
  return commander;
}

void expect_foreign_sender_fault(Bench& bench) {
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kFault, 2s)) << bench.zeusd().log();
  EXPECT_TRUE(bench.zeusd().wait_for_log("foreign_sender", 1s)) << bench.zeusd().log();
}

// In STANDBY, injected DBW_EnableCmd + DBW_SteeringCmd (valid counter and CRC) enable the ECU:
// zeusd must fault on seeing them, not only once the ECU raises its fault bit.
TEST(ZeusdBus, ForeignEnableAndSteeringFramesInStandbyFaultAtOnce) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  Bench bench("foreign_standby");
  CanInjector injector(bench);
  for (int i = 0; i < 10 && bench.zeusd().log().find(" to=FAULT ") == std::string::npos; ++i) {
    injector.send(injector.frame("DBW_EnableCmd", {{"EnableRequest", 1.0}}));
    injector.send(injector.frame(
        "DBW_SteeringCmd",
        {{"SteerAngleCmd", 0.16}, {"SteerRateLimit", 0.6}, {"SteerCmdActive", 1.0}}));
    std::this_thread::sleep_for(20ms);
  }
  expect_foreign_sender_fault(bench);
  // At once: the first thing zeusd saw wrong is the other sender, not the ECU's reaction.
  const std::string first = first_faults_line(bench.zeusd().log());
  EXPECT_NE(first.find("foreign_sender"), std::string::npos) << first;
  EXPECT_EQ(first.find("ecu_fault"), std::string::npos) << first;
}

// While engaged, one forged DBW_SteeringCmd (0.55 rad, the counter zeusd would send next).
TEST(ZeusdBus, ForgedSteeringCommandWhileEngagedFaults) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  Bench bench("foreign_engaged");
  const auto commander = drive(bench, "forged", 0.5);
  CanInjector injector(bench);
  injector.send(
      injector.frame("DBW_SteeringCmd",
                     {{"SteerAngleCmd", 0.55}, {"SteerRateLimit", 0.6}, {"SteerCmdActive", 1.0}}));
  expect_foreign_sender_fault(bench);
  EXPECT_NE(first_faults_line(bench.zeusd().log()).find("foreign_sender"), std::string::npos)
      << bench.zeusd().log();
}

// An old recording of an engaged drive replayed onto the bus with `zeus-can replay`.
TEST(ZeusdBus, ReplayedRecordingFaults) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  ZEUS_SKIP_UNLESS_BUILT(binary("zeus-can").empty() ? std::string("zeus-can") : std::string());
  Bench bench("foreign_replay");
  auto commander = drive(bench, "recorded", 0.5);
  std::this_thread::sleep_for(500ms);
  const auto old_recording = bench.dir() / "old_drive.log";
  std::filesystem::copy_file(bench.dir() / "bus.log", old_recording);  // zeusd's --record
  commander->signal(SIGKILL);
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kSafeStop, 2s)) << bench.zeusd().log();
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kStandby, 15s)) << bench.zeusd().log();
  ASSERT_EQ(bench.zeusd().log().find(" to=FAULT "), std::string::npos) << bench.zeusd().log();
  ChildProcess replay(
      {binary("zeus-can").string(), "replay", bench.bus_uri(), old_recording.string()},
      bench.dir() / "replay.log");
  expect_foreign_sender_fault(bench);
  replay.signal(SIGINT);
  replay.wait(5s);
}

// Feedback queued while zeusd stalls: zeusd and then the ECU freeze, the ECU stays frozen until
// zeusd has stepped again. Stamped with the drain time the queued frames looked fresh and the
// ECU's resumed frames arrived before they could look old: the gap was never seen.
TEST(ZeusdBus, FeedbackGapDuringAStallIsSeenByReceiveStamps) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  Bench bench("stall");
  const auto recording = bench.dir() / "bus.log";
  bench.zeusd().signal(SIGSTOP);
  std::this_thread::sleep_for(20ms);
  bench.sim().signal(SIGSTOP);
  std::this_thread::sleep_for(400ms);  // 4x the 100 ms lag limit of the 10 ms reports
  const auto size_before = std::filesystem::file_size(recording);
  bench.zeusd().signal(SIGCONT);
  // zeusd flushes its recording at the end of each step: once it grew, a step has run.
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (std::filesystem::file_size(recording) == size_before &&
         std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(1ms);
  }
  bench.sim().signal(SIGCONT);
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kFault, 2s)) << bench.zeusd().log();
  EXPECT_TRUE(bench.zeusd().wait_for_log("rx_lag", 1s)) << bench.zeusd().log();
}

// The controller's fault confinement state (error frames on vbus, as a controller driver
// emits them): warning is reported only, error-passive faults.
TEST(ZeusdBus, ErrorPassiveControllerFaultsWarningDoesNot) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  Bench bench("bus_state");
  ASSERT_TRUE(bench.control()
                  .request({{"cmd", "error_frames"}, {"count", 1}, {"state", "error_warning"}})
                  .value("ok", false));
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(bench.zeusd().log().find(" to=FAULT "), std::string::npos) << bench.zeusd().log();
  ASSERT_TRUE(bench.control()
                  .request({{"cmd", "error_frames"}, {"count", 1}, {"state", "error_passive"}})
                  .value("ok", false));
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kFault, 2s)) << bench.zeusd().log();
  EXPECT_TRUE(bench.zeusd().wait_for_log("bus_error", 1s)) << bench.zeusd().log();
}

// Bus-off while engaged: no frame reaches the car any more, the core must know.
TEST(ZeusdBus, BusOffWhileEngagedFaults) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  Bench bench("bus_off");
  const auto commander = drive(bench, "busoff", 0.5);
  ASSERT_TRUE(bench.control()
                  .request({{"cmd", "error_frames"}, {"count", 1}, {"state", "bus_off"}})
                  .value("ok", false));
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kFault, 2s)) << bench.zeusd().log();
  EXPECT_TRUE(bench.zeusd().wait_for_log("bus_error", 1s)) << bench.zeusd().log();
}

// An ECU that keeps DbwEnabled=1 while zeusd, in FAULT, sends EnableRequest=0 keeps actuating
// (a simulated ECU once did for 3.4 s). It must release on zeusd's first EnableRequest=0 frame: the
// next DBW_Status (20 ms cycle) says so.
TEST(ZeusdBus, EcuReleasesOnTheFirstEnableRequestZero) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  Bench bench("ecu_release");
  const auto commander = drive(bench, "release", 0.5);
  ASSERT_TRUE(bench.control()
                  .request({{"cmd", "bad_checksum"}, {"message", "DBW_SpeedReport"}, {"frames", 1}})
                  .value("ok", false));
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kFault, 3s)) << bench.zeusd().log();
  std::this_thread::sleep_for(500ms);
  const auto requests = bench.probe().signal("DBW_EnableCmd", "EnableRequest");
  const auto last_on =
      std::find_if(requests.rbegin(), requests.rend(), [](const auto& s) { return s.value > 0.5; });
  ASSERT_NE(last_on, requests.rend()) << "zeusd never asked the ECU to enable";
  ASSERT_NE(last_on, requests.rbegin()) << "zeusd still asks the ECU to enable";
  const std::int64_t released_ns = std::prev(last_on)->stamp_ns;  // the first EnableRequest=0
  const auto status = bench.probe().signal("DBW_Status", "DbwEnabled", released_ns);
  ASSERT_GT(status.size(), 10U);
  for (const auto& s : status) {
    if (s.stamp_ns < released_ns + 45'000'000) continue;  // two status cycles + delivery
    EXPECT_LT(s.value, 0.5) << "DbwEnabled=1 "
                            << static_cast<double>(s.stamp_ns - released_ns) / 1e6
                            << " ms after zeusd's EnableRequest=0";
  }
}

}  // namespace
}  // namespace zeus::itest
