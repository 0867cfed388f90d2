// The stack as processes on vbus: zeusd + zeus-vehicle-sim + a commanding client
// process, every timing measured on the recorded bus (probe stamps, CLOCK_REALTIME) against
// the client's own send stamps.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "support/bench.hpp"
#include "zeus/testing/dds_domain.hpp"

namespace zeus::itest {
namespace {

using namespace std::chrono_literals;

double speed_of(const nlohmann::json& state) {
  return state.value("speed_mps", 0.0);
}
std::string gear_of(const nlohmann::json& state) {
  return state.value("gear", std::string());
}

// Engages a commander and waits until the car rolls faster than `speed_mps`.
std::unique_ptr<ChildProcess> drive(Bench& bench, const std::string& name, double speed_mps,
                                    std::vector<std::string> args = {}) {
  auto commander = bench.start_commander(name, std::move(args));
  EXPECT_TRUE(bench.wait_for_mode(safety::Mode::kEngaged, 15s))
      << bench.zeusd().log() << commander->log() << read_file(bench.command_log(name));
  EXPECT_TRUE(bench.wait_for_sim([&](const auto& s) { return speed_of(s) > speed_mps; }, 15s))
      << bench.control().state().dump();
  return commander;
}

// The first accel command frame after the last command that departs from the commanded accel
// downwards: the safe-stop ramp. It is jerk-limited over the time since the previous frame, so
// when the watchdog step comes 1-2 ms after a tick the first frame is only ~0.005-0.01 m/s^2
// lower: any step of at least the signal's resolution (0.001) counts.
std::optional<std::int64_t> first_safe_stop_frame(Bench& bench, const SentCommand& last) {
  for (const auto& s : bench.probe().signal("DBW_AccelCmd", "AccelCmd", last.wall_ns)) {
    if (s.value < last.accel_mps2 - 0.0005) return s.stamp_ns;
  }
  return std::nullopt;
}

void expect_safe_stop_after_losing_the_commander(Bench& bench, const std::string& name) {
  std::this_thread::sleep_for(300ms);  // let the frames after the loss be recorded
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kSafeStop, 2s)) << bench.zeusd().log();
  // The last valid command is the newest one zeusd held, matched by sequence in the client's
  // log (written before each send, so a kill right after a send cannot hide it).
  const auto sequence = last_command_before(bench.zeusd().log(), safety::Mode::kSafeStop);
  ASSERT_TRUE(sequence.has_value()) << bench.zeusd().log();
  const auto last = sent_with_sequence(bench.command_log(name), *sequence);
  ASSERT_TRUE(last.has_value()) << "command #" << *sequence << " is not in the client's log\n"
                                << read_file(bench.command_log(name));
  const auto first = first_safe_stop_frame(bench, *last);
  ASSERT_TRUE(first.has_value()) << "no safe-stop frame on the bus";
  const double latency_ms = static_cast<double>(*first - last->wall_ns) / 1e6;
  ::testing::Test::RecordProperty("safe_stop_latency_ms", std::to_string(latency_ms));
  std::printf("first safe-stop frame %.1f ms after the last valid command\n", latency_ms);
  EXPECT_LE(latency_ms, 110.0);
  EXPECT_GT(latency_ms, 50.0) << "safe stop before the watchdog could have fired?";
  // Standstill, then Park, then STANDBY (stop complete).
  EXPECT_TRUE(bench.wait_for_sim([](const auto& s) { return std::abs(speed_of(s)) < 0.05; }, 10s))
      << bench.control().state().dump();
  EXPECT_TRUE(bench.wait_for_sim([](const auto& s) { return gear_of(s) == "park"; }, 10s))
      << bench.control().state().dump();
  EXPECT_TRUE(bench.wait_for_mode(safety::Mode::kStandby, 10s)) << bench.zeusd().log();
}

TEST(ZeusdVehicle, EngagesAndFollowsASteeringAndAccelProfile) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  Bench bench("follow");
  const auto commander = drive(bench, "follow", 1.0, {"--cruise", "3.0"});
  const std::int64_t from_ns = last_sent(bench.command_log("follow"))->wall_ns;
  std::this_thread::sleep_for(2500ms);
  // The steering commands on the bus follow the client's sine (both signs, inside limits).
  const auto steer = bench.probe().signal("DBW_SteeringCmd", "SteerAngleCmd", from_ns);
  ASSERT_GT(steer.size(), 200u);
  const auto [lo, hi] = std::minmax_element(steer.begin(), steer.end(),
                                            [](auto& a, auto& b) { return a.value < b.value; });
  EXPECT_LT(lo->value, -0.05);
  EXPECT_GT(hi->value, 0.05);
  EXPECT_LE(hi->value, bench.profile().limits.steer_angle_max_rad);
  // ... and the simulated car does: it moves, in Drive, and its steering follows.
  const auto state = bench.control().state();
  EXPECT_GT(speed_of(state), 1.0) << state.dump();
  EXPECT_EQ(gear_of(state), "drive") << state.dump();
  // Commands are sent at their DBC cycle times: DBW_SteeringCmd every 10 ms.
  const double span_s = static_cast<double>(steer.back().stamp_ns - steer.front().stamp_ns) / 1e9;
  EXPECT_NEAR(static_cast<double>(steer.size() - 1) / span_s, 100.0, 10.0);
  const auto gear = bench.probe().signal("DBW_GearCmd", "GearRequest", from_ns);
  EXPECT_NEAR(static_cast<double>(gear.size()) / span_s, 20.0, 4.0);
}

TEST(ZeusdVehicle, SigkillOfTheClientSafeStopsWithin110Ms) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  Bench bench("sigkill");
  auto commander = drive(bench, "killed", 1.0);
  commander->signal(SIGKILL);
  expect_safe_stop_after_losing_the_commander(bench, "killed");
}

TEST(ZeusdVehicle, SigstopOfTheClientSafeStopsWithin110Ms) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  Bench bench("sigstop");
  auto commander = drive(bench, "frozen", 1.0);
  commander->signal(SIGSTOP);
  expect_safe_stop_after_losing_the_commander(bench, "frozen");
  commander->signal(SIGCONT);
  // Thawed, its commands are stale or refused: the car stays stopped.
  std::this_thread::sleep_for(500ms);
  EXPECT_LT(std::abs(speed_of(bench.control().state())), 0.05);
}

TEST(ZeusdVehicle, DriverOverrideDropsToStandbyWithinOneCycle) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  Bench bench("override");
  const auto commander = drive(bench, "override", 0.5);
  const auto reply =
      bench.control().request({{"cmd", "override"}, {"steer_torque_nm", 6.0}, {"duration_s", 2.0}});
  ASSERT_TRUE(reply.value("ok", false)) << reply.dump();
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kStandby, 2s)) << bench.zeusd().log();
  std::this_thread::sleep_for(200ms);
  // The first report carrying the driver's torque, then: at most one more steering command
  // with the actuator active (the one possibly already sent in the same cycle).
  const auto torque = bench.probe().signal("DBW_SteeringReport", "DriverTorque");
  const auto over = std::find_if(torque.begin(), torque.end(), [&](const auto& s) {
    return std::abs(s.value) > bench.profile().limits.override_steer_torque_nm;
  });
  ASSERT_NE(over, torque.end());
  const auto active = bench.probe().signal("DBW_SteeringCmd", "SteerCmdActive", over->stamp_ns);
  ASSERT_FALSE(active.empty());
  const auto still_active =
      std::count_if(active.begin(), active.end(), [](const auto& s) { return s.value > 0.5; });
  EXPECT_LE(still_active, 1);
  const auto first_off =
      std::find_if(active.begin(), active.end(), [](const auto& s) { return s.value < 0.5; });
  ASSERT_NE(first_off, active.end());
  std::printf("actuation off %.1f ms after the override report\n",
              static_cast<double>(first_off->stamp_ns - over->stamp_ns) / 1e6);
  // Re-engaging needs an explicit arm: the client's engage alone is refused.
  EXPECT_EQ(bench.zeusd().log().find("to=ENGAGED", bench.zeusd().log().find("to=STANDBY")),
            std::string::npos);
}

// Feedback silence, frozen counters and bad checksums in every mode: the fault matrix
// (fault_matrix_test.cpp).

TEST(ZeusdVehicle, SigtermWhileEngagedSafeStopsThenExits) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  Bench bench("sigterm");
  const auto commander = drive(bench, "sigterm", 1.5);
  const std::int64_t term_ns = last_sent(bench.command_log("sigterm"))->wall_ns;
  bench.zeusd().signal(SIGTERM);
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kSafeStop, 1s)) << bench.zeusd().log();
  EXPECT_TRUE(bench.zeusd().running()) << "zeusd must not exit while the car moves";
  const auto code = bench.zeusd().exit_code(20s);
  ASSERT_TRUE(code.has_value()) << bench.zeusd().log();
  EXPECT_EQ(*code, 0) << bench.zeusd().log();
  EXPECT_NE(bench.zeusd().log().find("shutdown_complete"), std::string::npos);
  const auto state = bench.control().state();
  EXPECT_LT(std::abs(speed_of(state)), 0.05) << state.dump();
  // The car was braked on the bus after the signal: the profile splits a deceleration into
  // the powertrain's share (AccelCmd, down to its propulsion minimum) and the friction brake.
  const auto accel = bench.probe().signal("DBW_AccelCmd", "AccelCmd", term_ns);
  const auto brake = bench.probe().signal("DBW_BrakeCmd", "BrakeDecelCmd", term_ns);
  const auto less = [](auto& a, auto& b) { return a.value < b.value; };
  const auto min_accel = std::min_element(accel.begin(), accel.end(), less);
  const auto max_brake = std::max_element(brake.begin(), brake.end(), less);
  ASSERT_NE(min_accel, accel.end());
  ASSERT_NE(max_brake, brake.end());
  EXPECT_TRUE(min_accel->value < -0.9 || max_brake->value > 0.5)
      << "min AccelCmd " << min_accel->value << ", max BrakeDecelCmd " << max_brake->value;
}

TEST(ZeusdVehicle, BadConfigIsAClearErrorAndNonZeroExit) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  const auto dir = test_dir("badconfig");
  const auto run = [&](const std::string& name, const std::string& yaml) {
    const auto path = dir / (name + ".yaml");
    std::ofstream(path) << yaml;
    ChildProcess zeusd({binary("zeusd").string(), "--config", path.string()},
                       dir / (name + ".log"));
    const auto code = zeusd.exit_code(10s);
    EXPECT_TRUE(code.has_value());
    return std::make_pair(code.value_or(-999), zeusd.log());
  };
  {
    const auto [code, log] = run("typo", "vehicle:\n  profile: x.yaml\ncontrol:\n  rate: 100\n");
    EXPECT_EQ(code, 2);
    EXPECT_NE(log.find("typo.yaml:4:3: control.rate: unknown key; allowed: "), std::string::npos)
        << log;
  }
  {
    const auto [code, log] = run("value", "vehicle: {profile: x.yaml}\ncontrol: {rate_hz: -4}\n");
    EXPECT_EQ(code, 2);
    EXPECT_NE(log.find("control.rate_hz: outside [10, 1000] (-4)"), std::string::npos) << log;
  }
  {
    const auto [code, log] = run("profile", "vehicle: {profile: /nonexistent/p.yaml}\n");
    EXPECT_EQ(code, 2);
    EXPECT_NE(log.find("/nonexistent/p.yaml"), std::string::npos) << log;
  }
  {
    const auto [code, log] =
        run("bus", std::string("vehicle: {profile: ") + ZEUS_SOURCE_DIR +
                       "/daemon/profiles/zeus_dbw.yaml}\ncan: {bus: 'carrier:pigeon'}\n");
    EXPECT_EQ(code, 2);
    EXPECT_NE(log.find("key 'can.bus'"), std::string::npos) << log;
    EXPECT_NE(log.find("carrier:pigeon"), std::string::npos) << log;
  }
  {  // gm_global_a's DBC is the user's to give: without it zeusd says how, by flag and key
    const auto [code, log] = run("gm", std::string("vehicle: {profile: ") + ZEUS_SOURCE_DIR +
                                           "/daemon/profiles/gm_global_a.yaml}\n");
    EXPECT_EQ(code, 2);
    EXPECT_NE(log.find("dbc_supplied_by_user: this profile's DBC is supplied by the user"),
              std::string::npos)
        << log;
    EXPECT_NE(log.find("give it with zeusd --dbc FILE or the key 'vehicle.dbc' in " +
                       (dir / "gm.yaml").string()),
              std::string::npos)
        << log;
  }
}

// control.realtime_priority: the control thread (the process's main thread, tid = pid) and
// Cyclone's receive threads run SCHED_FIFO, the log writer at SCHED_FIFO 1, every other thread
// (Cyclone's timers and delivery queues, the drivers') keeps normal scheduling; without the
// privilege zeusd refuses to start and says why.
TEST(ZeusdVehicle, RealtimePriorityIsTheControlThreadsOnlyOrAStartupError) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  if (::geteuid() != 0) GTEST_SKIP() << "needs root (CAP_SYS_NICE) to grant SCHED_FIFO";
  const auto dir = test_dir("realtime");
  const auto config = dir / "zeusd.yaml";
  const zeus::testing::DdsDomainLease domain;
  std::ofstream(config) << "vehicle: {profile: " << ZEUS_SOURCE_DIR
                        << "/daemon/profiles/zeus_dbw.yaml}\n"
                        << "can: {bus: 'vbus:" << unique_bus_name("realtime") << "'}\n"
                        << "link: {domain_id: " << domain.id() << ", stop_socket: '"
                        << (dir / "zeusd.sock").string()
                        << "', unsecured_anyone_may_command: true}\n"
                        << "control: {realtime_priority: 20}\n";
  {
    ChildProcess zeusd({binary("zeusd").string(), "--config", config.string()}, dir / "rt.log");
    ASSERT_TRUE(zeusd.wait_for_log("started profile=", 10s)) << zeusd.log();
    EXPECT_NE(zeusd.log().find("realtime_priority policy=SCHED_FIFO priority=20"),
              std::string::npos);
    EXPECT_EQ(::sched_getscheduler(zeusd.pid()), SCHED_FIFO);
    int others = 0, fifo_others = 0, fifo_receive = 0, log_writers = 0;
    for (const auto& task : std::filesystem::directory_iterator(
             std::filesystem::path("/proc") / std::to_string(zeusd.pid()) / "task")) {
      const pid_t tid = std::stoi(task.path().filename().string());
      if (tid == zeusd.pid()) continue;
      std::string name;
      std::getline(std::ifstream(task.path() / "comm"), name);
      const bool fifo = ::sched_getscheduler(tid) == SCHED_FIFO;
      if (name == "recv" || name == "recvUC" || name == "recvMC") {
        fifo_receive += fifo ? 1 : 0;
        EXPECT_TRUE(fifo) << name;
      } else if (name == "zeusd-log") {
        // Just above normal scheduling: it holds the log queue the control thread appends to.
        ++log_writers;
        sched_param param{};
        ::sched_getparam(tid, &param);
        EXPECT_TRUE(fifo && param.sched_priority == 1) << name;
      } else {
        ++others;
        fifo_others += fifo ? 1 : 0;
      }
    }
    EXPECT_GE(fifo_receive, 1);  // recvUC delivers the commands zeusd steps on arrival
    EXPECT_GT(others, 3);        // tev, gc, dq.* at least
    EXPECT_EQ(fifo_others, 0);
    EXPECT_EQ(log_writers, 1);
    zeusd.signal(SIGINT);
    EXPECT_EQ(zeusd.exit_code(10s).value_or(-1), 0);
  }
  // Without CAP_SYS_NICE (and RLIMIT_RTPRIO 0, the default) the request cannot be granted.
  ChildProcess denied({"/usr/bin/setpriv", "--bounding-set=-sys_nice", "--inh-caps=-sys_nice",
                       binary("zeusd").string(), "--config", config.string()},
                      dir / "denied.log");
  EXPECT_EQ(denied.exit_code(10s).value_or(-1), 2);
  EXPECT_NE(denied.log().find("key 'control.realtime_priority': value 20: cannot run the control "
                              "thread at SCHED_FIFO 20"),
            std::string::npos)
      << denied.log();
}

}  // namespace
}  // namespace zeus::itest
