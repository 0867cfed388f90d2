// The fault matrix's cells (fault_matrix.cpp, the table docs/safety.md shows) on the real
// stack over vbus: each test puts the car in its cell's mode, does the fault and checks the end
// state, the deadline and the bus. While the car is actuated the deadline is measured on the
// bus (probe stamps, CLOCK_REALTIME): from just before the fault was asked for to the first
// inactive steering frame; outside ENGAGED nothing is actuated and the transition is checked
// in zeusd's log within the deadline plus a second of log polling.
#include "fault_matrix.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <regex>
#include <thread>

#include "support/bench.hpp"
#include "support/can_injector.hpp"
#include "support/ports.hpp"
#include "support/udp_partition.hpp"
#include "zeus/hal/clock.hpp"

namespace zeus::itest {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

double speed_of(const json& state) {
  return state.value("speed_mps", 0.0);
}

// The bench in the cell's mode: STANDBY as started, ARMED or ENGAGED by a commanding client
// (ENGAGED: rolling faster than `speed_mps`). The client is returned so it keeps streaming.
std::unique_ptr<ChildProcess> enter(Bench& bench, CellMode mode, double speed_mps = 0.5,
                                    std::vector<std::string> args = {}) {
  if (mode == CellMode::kStandby) return nullptr;
  if (mode == CellMode::kArmed) args.push_back("--arm-only");
  auto commander = bench.start_commander("client", std::move(args));
  const auto reached = mode == CellMode::kArmed ? safety::Mode::kArmed : safety::Mode::kEngaged;
  EXPECT_TRUE(bench.wait_for_mode(reached, 15s))
      << bench.zeusd().log() << commander->log() << read_file(bench.command_log("client"));
  if (mode == CellMode::kEngaged) {
    EXPECT_TRUE(bench.wait_for_sim([&](const json& s) { return speed_of(s) > speed_mps; }, 15s))
        << bench.control().state().dump();
  }
  return commander;
}

void inject(Bench& bench, const json& request) {
  const auto reply = bench.control().request(request);
  ASSERT_TRUE(reply.value("ok", false)) << request.dump() << ": " << reply.dump();
}

// The first inactive steering frame at or after `since_ns`.
std::optional<std::int64_t> first_inactive_steering(Bench& bench, std::int64_t since_ns) {
  for (const auto& s : bench.probe().signal("DBW_SteeringCmd", "SteerCmdActive", since_ns)) {
    if (s.value < 0.5) return s.stamp_ns;
  }
  return std::nullopt;
}

std::size_t active_steering_frames(Bench& bench, std::int64_t since_ns = 0) {
  std::size_t n = 0;
  for (const auto& s : bench.probe().signal("DBW_SteeringCmd", "SteerCmdActive", since_ns)) {
    n += s.value > 0.5 ? 1 : 0;
  }
  return n;
}

// A fault injected through the simulated car, ending in `end` with `name` in zeusd's log.
struct SimFault {
  json request;
  safety::Mode end;
  std::string name;  // the fault (rx_lag, ...) or the transition's event (driver_override)
};

void run_sim_fault(const FaultCell& cell, const SimFault& fault) {
  Bench bench(std::string(cell.id));
  const auto client = enter(bench, cell.mode);
  if (::testing::Test::HasFatalFailure()) return;
  std::this_thread::sleep_for(200ms);
  const std::int64_t t0 = hal::realtime_ns();
  inject(bench, fault.request);
  const auto deadline = std::chrono::milliseconds(cell.deadline_ms);
  const bool stays = cell.mode == CellMode::kStandby && fault.end == safety::Mode::kStandby;
  if (stays) {
    // No edge exists: nothing changes, nothing faults, nothing is actuated.
    std::this_thread::sleep_for(1s);
    EXPECT_EQ(bench.zeusd().log().find(" to="), std::string::npos) << bench.zeusd().log();
    EXPECT_EQ(bench.zeusd().log().find("faults "), std::string::npos) << bench.zeusd().log();
  } else {
    ASSERT_TRUE(bench.wait_for_mode(fault.end, deadline + 1s)) << bench.zeusd().log();
    EXPECT_TRUE(bench.zeusd().wait_for_log(fault.name, 1s)) << bench.zeusd().log();
  }
  std::this_thread::sleep_for(300ms);  // the frames after the reaction are recorded
  if (cell.mode == CellMode::kEngaged) {
    const auto off = first_inactive_steering(bench, t0);
    ASSERT_TRUE(off.has_value()) << "no inactive steering frame after the fault";
    const double ms = static_cast<double>(*off - t0) / 1e6;
    ::testing::Test::RecordProperty("reaction_ms", std::to_string(ms));
    std::printf("%s: actuation off %.1f ms after the fault was asked for\n", cell.id.data(), ms);
    EXPECT_LE(ms, cell.deadline_ms);
    EXPECT_EQ(active_steering_frames(bench, *off), 0u) << "actuated again after the reaction";
  } else {
    EXPECT_EQ(active_steering_frames(bench), 0u) << "actuated outside ENGAGED";
  }
}

// zeusd SIGKILLed while its client streams and the car moves; the ECU's own command timeout is
// all that acts until zeusd is back, and the restarted zeusd must say the car moves without
// it, grant no lease, and the client must be told why its commands are refused.
void zeusd_restart(const FaultCell& cell) {
  Bench bench(std::string(cell.id));
  auto client = enter(bench, CellMode::kEngaged, 2.0, {"--accel", "1.5", "--cruise", "4"});
  if (::testing::Test::HasFatalFailure()) return;
  const std::int64_t killed_ns = hal::realtime_ns();
  bench.zeusd().signal(SIGKILL);
  ASSERT_EQ(bench.zeusd().exit_code(5s).value_or(0), -SIGKILL);
  // The ECU releases on its own command timeout (the DBC's FaultCmdTimeout).
  std::this_thread::sleep_for(400ms);
  const auto enabled = bench.probe().signal("DBW_Status", "DbwEnabled", killed_ns);
  ASSERT_FALSE(enabled.empty());
  const auto released =
      std::find_if(enabled.begin(), enabled.end(), [](const auto& s) { return s.value < 0.5; });
  ASSERT_NE(released, enabled.end()) << "the ECU still follows a dead zeusd";
  const double release_ms = static_cast<double>(released->stamp_ns - killed_ns) / 1e6;
  std::printf("the ECU released %.1f ms after zeusd died\n", release_ms);
  EXPECT_LE(release_ms, cell.deadline_ms);
  const double moving_mps = speed_of(bench.control().state());
  ASSERT_GT(moving_mps, 0.5) << "the car stopped before zeusd was back";

  const std::int64_t restarted_ns = hal::realtime_ns();
  bench.restart_zeusd();
  EXPECT_TRUE(bench.zeusd().wait_for_log("started_while_moving speed_mps=", 2s))
      << bench.zeusd().log();
  EXPECT_EQ(bench.zeusd().log().find("to=ENGAGED"), std::string::npos) << bench.zeusd().log();
  // The client is told, not left streaming into rejections.
  const auto client_log = bench.command_log("client");
  const auto told = [&] {
    return read_file(client_log).find("lease_lost why=") != std::string::npos;
  };
  for (int i = 0; i < 50 && !told(); ++i) std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(told()) << read_file(client_log) << bench.zeusd().log();
  const std::string text = read_file(client_log);
  EXPECT_NE(text.find("zeusd restarted?"), std::string::npos) << text;
  // Nothing was actuated by the new zeusd.
  EXPECT_EQ(active_steering_frames(bench, restarted_ns), 0u);
}

// The recording's file system fills while the car is engaged: zeusd says so and drives on.
void disk_full(const FaultCell& cell) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to mount a small tmpfs";
  const auto full =
      std::filesystem::temp_directory_path() / ("zeus-diskfull-" + std::to_string(::getpid()));
  std::filesystem::create_directories(full);
  if (::mount("tmpfs", full.c_str(), "tmpfs", 0, "size=96k") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs at " << full << ": " << std::strerror(errno);
  }
  struct Unmount {
    std::filesystem::path path;
    ~Unmount() {
      ::umount2(path.c_str(), MNT_DETACH);
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
  } unmount{full};
  BenchOptions options;
  options.recording_path = full / "bus.log";
  options.check_envelope = false;  // the recording is cut short on purpose
  Bench bench(std::string(cell.id), options);
  auto client = enter(bench, CellMode::kEngaged);
  if (::testing::Test::HasFatalFailure()) return;
  ASSERT_TRUE(bench.zeusd().wait_for_log("recording_failed reason=", 20s)) << bench.zeusd().log();
  EXPECT_NE(bench.zeusd().log().find("No space left on device"), std::string::npos)
      << bench.zeusd().log();
  EXPECT_TRUE(bench.zeusd().wait_for_log(
      [](const std::string& log) {
        const auto failed = log.find("recording_failed");
        return failed != std::string::npos &&
               log.find("recording=false", failed) != std::string::npos;
      },
      3s))
      << bench.zeusd().log();
  const std::string log = bench.zeusd().log();
  EXPECT_EQ(log.find("to=", log.find("to=ENGAGED") + 1), std::string::npos) << log;
  EXPECT_GT(speed_of(bench.control().state()), 0.5);
}

// A client streaming good commands with a bad one every 0.5 s (the commander's --poison): the
// car stays engaged and every frame inside the envelope (the bench's checker judges each).
void poisoned_commands(const FaultCell& cell, const std::string& kind) {
  Bench bench(std::string(cell.id));
  auto client = enter(bench, CellMode::kEngaged, 0.5, {"--poison", kind});
  if (::testing::Test::HasFatalFailure()) return;
  const auto poisoned = [&] {
    const std::string text = read_file(bench.command_log("client"));
    std::size_t n = 0;
    for (auto at = text.find("poisoned kind="); at != std::string::npos;
         at = text.find("poisoned kind=", at + 1)) {
      ++n;
    }
    return n;
  };
  for (int i = 0; i < 60 && poisoned() < 4; ++i) std::this_thread::sleep_for(100ms);
  ASSERT_GE(poisoned(), 4u) << read_file(bench.command_log("client"));
  std::this_thread::sleep_for(300ms);
  const std::string log = bench.zeusd().log();
  EXPECT_EQ(log.find("to=", log.find("to=ENGAGED") + 1), std::string::npos) << log;
  const auto& limits = bench.profile().limits;
  for (const auto& s : bench.probe().signal("DBW_SteeringCmd", "SteerAngleCmd")) {
    ASSERT_LE(std::abs(s.value), limits.steer_angle_max_rad + 1e-3);
    if (kind == "future") {
      ASSERT_LT(std::abs(s.value), 0.25) << "the future command steered";
    }
  }
  for (const auto& s : bench.probe().signal("DBW_AccelCmd", "AccelCmd")) {
    ASSERT_LE(s.value, limits.accel_max_mps2 + 1e-3);
  }
  // Rejected by the core (command_rejected field=...) or by the link (link_event kind=command
  // rejected): either is logged.
  if (kind != "huge") {
    EXPECT_TRUE(log.find("command_rejected") != std::string::npos ||
                log.find("kind=command rejected") != std::string::npos)
        << log;
  }
}

// zeusd's log after byte `from`.
std::string log_since(Bench& bench, std::size_t from) {
  const std::string log = bench.zeusd().log();
  return from < log.size() ? log.substr(from) : std::string();
}

// The armed client SIGKILLed: its liveliness goes, the lease with it, and the car disarms
// (nobody inherits another client's readiness to take the car).
void client_killed_armed(const FaultCell& cell) {
  Bench bench(std::string(cell.id));
  auto client = enter(bench, CellMode::kArmed);
  if (::testing::Test::HasFatalFailure()) return;
  std::this_thread::sleep_for(200ms);
  const std::size_t mark = bench.zeusd().log().size();
  const auto killed = std::chrono::steady_clock::now();
  client->signal(SIGKILL);
  ASSERT_TRUE(bench.zeusd().wait_for_log(
      [&](const std::string& log) {
        return log.find("from=ARMED to=STANDBY", mark) != std::string::npos;
      },
      std::chrono::milliseconds(cell.deadline_ms) + 1s))
      << bench.zeusd().log();
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - killed).count();
  std::printf("%s: STANDBY seen in the log %.0f ms after the kill\n", cell.id.data(), ms);
  const std::string after = log_since(bench, mark);
  EXPECT_NE(after.find("commander lost"), std::string::npos) << after;
  EXPECT_EQ(after.find("faults "), std::string::npos) << after;
  EXPECT_EQ(active_steering_frames(bench), 0u) << "actuated outside ENGAGED";
}

// The client stays alive (liveliness and heartbeats hold) but falls to 8 Hz: every gap is
// longer than the command timeout.
void slow_client(const FaultCell& cell) {
  Bench bench(std::string(cell.id));
  auto client =
      enter(bench, CellMode::kEngaged, 0.5, {"--slow-after-s", "3", "--slow-rate-hz", "8"});
  if (::testing::Test::HasFatalFailure()) return;
  ASSERT_TRUE(bench.zeusd().wait_for_log(" to=SAFE_STOP ", 5s)) << bench.zeusd().log();
  EXPECT_NE(read_file(bench.command_log("client")).find("slowed rate_hz=8"), std::string::npos)
      << read_file(bench.command_log("client"));
  EXPECT_NE(bench.zeusd().log().find("to=SAFE_STOP event=command_timeout"), std::string::npos)
      << bench.zeusd().log();
  expect_safe_stop_after_losing_the_commander(bench, "client", cell.deadline_ms);
}

// Every datagram to and from the streaming client dropped: zeusd hears nothing more from it.
// Healed, the client's commands belong to a lease that is gone: the car stays stopped.
void dds_partition(const FaultCell& cell) {
  if (const std::string why = UdpPartition::unavailable(); !why.empty()) GTEST_SKIP() << why;
  Bench bench(std::string(cell.id));
  auto client = enter(bench, CellMode::kEngaged, 1.0);
  if (::testing::Test::HasFatalFailure()) return;
  auto partition = std::make_unique<UdpPartition>(client->pid());
  std::printf("%s: %zu UDP ports of the client cut off\n", cell.id.data(),
              partition->ports().size());
  expect_safe_stop_after_losing_the_commander(bench, "client", cell.deadline_ms);
  partition.reset();
  std::this_thread::sleep_for(1s);
  const std::string log = bench.zeusd().log();
  EXPECT_EQ(log.find("to=ENGAGED", log.find("to=SAFE_STOP")), std::string::npos) << log;
  EXPECT_LT(std::abs(speed_of(bench.control().state())), 0.05);
}

// One DBW_SteeringCmd from another node on the bus while ARMED (counter in sequence, CRC
// right): zeusd faults on seeing it.
void foreign_sender_armed(const FaultCell& cell) {
  Bench bench(std::string(cell.id));
  auto client = enter(bench, CellMode::kArmed);
  if (::testing::Test::HasFatalFailure()) return;
  std::this_thread::sleep_for(200ms);
  CanInjector injector(bench);
  injector.send(
      injector.frame("DBW_SteeringCmd",
                     {{"SteerAngleCmd", 0.2}, {"SteerRateLimit", 0.6}, {"SteerCmdActive", 1.0}}));
  ASSERT_TRUE(
      bench.wait_for_mode(safety::Mode::kFault, std::chrono::milliseconds(cell.deadline_ms) + 1s))
      << bench.zeusd().log();
  EXPECT_TRUE(bench.zeusd().wait_for_log("foreign_sender", 1s)) << bench.zeusd().log();
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(active_steering_frames(bench), 1u) << "only the injected frame may be active";
}

// Protocol error frames (bit errors) with no controller state in them: counted, not a fault;
// the car drives on.
void error_frames_engaged(const FaultCell& cell) {
  Bench bench(std::string(cell.id));
  auto client = enter(bench, CellMode::kEngaged);
  if (::testing::Test::HasFatalFailure()) return;
  const std::size_t mark = bench.zeusd().log().size();
  const std::int64_t t0 = hal::realtime_ns();
  for (int i = 0; i < 10; ++i) {
    inject(bench, {{"cmd", "error_frames"}, {"kind", "protocol"}, {"count", 20}});
    std::this_thread::sleep_for(50ms);
  }
  std::this_thread::sleep_for(1500ms);  // a status line after them
  const std::string after = log_since(bench, mark);
  EXPECT_EQ(after.find(" to="), std::string::npos) << after;
  EXPECT_EQ(after.find("faults "), std::string::npos) << after;
  const std::regex counted(R"(rx_error_frames=(\d+))");
  std::uint64_t seen = 0;
  for (std::sregex_iterator it(after.begin(), after.end(), counted), end; it != end; ++it) {
    seen = std::stoull((*it)[1]);
  }
  EXPECT_EQ(seen, 200u) << "zeusd's status does not count the error frames:\n" << after;
  // Steering stayed active all along (a 10 ms cycle over the ~2 s).
  EXPECT_GT(active_steering_frames(bench, t0), 150u);
  EXPECT_EQ(active_steering_frames(bench, t0),
            bench.probe().signal("DBW_SteeringCmd", "SteerCmdActive", t0).size());
}

// The GNSS receiver turns into a noise source (zeus-gnss-sim's SIGUSR2) while the car drives
// above the slow cap: bytes keep arriving but no fix decodes from them, so the driver goes
// stale and its `slow` rule caps the speed without stopping the car.
void garbage_gnss(const FaultCell& cell) {
  ZEUS_SKIP_UNLESS_BUILT(binary("zeus-gnss-sim").empty() ? std::string("zeus-gnss-sim")
                                                         : std::string());
  const std::uint16_t port = free_loopback_port(SOCK_STREAM);
  BenchOptions options;
  options.extra_yaml =
      "drivers:\n  - {name: gnss, kind: gnss, uri: \"tcp:127.0.0.1:" + std::to_string(port) +
      "?backoff_ms=50&max_backoff_ms=200\", expected_rate_hz: 10, reaction: slow}\n";
  Bench bench(std::string(cell.id), options);
  ChildProcess gnss({binary("zeus-gnss-sim").string(), "--output",
                     "tcp-listen:127.0.0.1:" + std::to_string(port), "--rate-hz", "10"},
                    bench.dir() / "gnss-sim.log");
  ASSERT_TRUE(bench.zeusd().wait_for_log("driver_health name=gnss status=ok ", 10s))
      << bench.zeusd().log();
  const double cap = bench.profile().limits.slow_speed_mps;
  auto client = enter(bench, CellMode::kEngaged, cap + 0.5,
                      {"--accel", "1.5", "--cruise", std::to_string(cap + 3.0)});
  if (::testing::Test::HasFatalFailure()) return;
  const std::size_t mark = bench.zeusd().log().size();
  const std::int64_t t0 = hal::realtime_ns();
  gnss.signal(SIGUSR2);
  ASSERT_TRUE(bench.zeusd().wait_for_log(
      [&](const std::string& log) {
        return log.find("driver_health name=gnss status=stale ", mark) != std::string::npos;
      },
      3s))
      << bench.zeusd().log();
  std::this_thread::sleep_for(1500ms);
  const std::string after = log_since(bench, mark);
  const auto accel = bench.probe().signal("DBW_AccelCmd", "AccelCmd", t0);
  ASSERT_FALSE(accel.empty());
  const double overspeed_decel = bench.profile().limits.overspeed_decel_mps2;
  EXPECT_TRUE(std::any_of(accel.begin(), accel.end(),
                          [&](const auto& s) { return s.value <= -overspeed_decel + 0.05; }))
      << "no capped command after the GNSS went bad; first " << accel.front().value;
  EXPECT_EQ(after.find(" to="), std::string::npos) << "slow must not change the mode: " << after;
  EXPECT_TRUE(gnss.running()) << "the receiver stopped instead of sending noise: " << gnss.log();
  gnss.signal(SIGTERM);
  gnss.wait(5s);
}

const std::map<std::string_view, std::function<void(const FaultCell&)>>& drivers() {
  using safety::Mode;
  const auto sim = [](json request, Mode end, std::string name) {
    return [=](const FaultCell& cell) { run_sim_fault(cell, {request, end, name}); };
  };
  const json silence = {{"cmd", "silence"}, {"duration_s", 1.0}};
  const json counter = {{"cmd", "bad_counter"}, {"message", "DBW_SteeringReport"}, {"frames", 3}};
  const json checksum = {{"cmd", "bad_checksum"}, {"message", "DBW_SpeedReport"}, {"frames", 3}};
  const json passive = {{"cmd", "error_frames"}, {"count", 1}, {"state", "error_passive"}};
  const json bus_off = {{"cmd", "error_frames"}, {"count", 1}, {"state", "bus_off"}};
  const json torque = {{"cmd", "override"}, {"steer_torque_nm", 6.0}, {"duration_s", 1.0}};
  const json brake = {{"cmd", "override"}, {"brake_pedal_pct", 60.0}, {"duration_s", 1.0}};
  const json accel = {{"cmd", "override"}, {"accel_pedal_pct", 60.0}, {"duration_s", 1.0}};
  const json ecu_fault = {{"cmd", "ecu_fault"}, {"kind", "steer"}};
  const json ignore_enable = {{"cmd", "ignore_enable"}};
  static const std::map<std::string_view, std::function<void(const FaultCell&)>> table = {
      {"FeedbackSilenceStandby", sim(silence, Mode::kFault, "rx_lag")},
      {"FeedbackSilenceArmed", sim(silence, Mode::kFault, "rx_lag")},
      {"FeedbackSilenceEngaged", sim(silence, Mode::kFault, "rx_lag")},
      {"FrozenCounterStandby", sim(counter, Mode::kFault, "rx_counter")},
      {"FrozenCounterArmed", sim(counter, Mode::kFault, "rx_counter")},
      {"FrozenCounterEngaged", sim(counter, Mode::kFault, "rx_counter")},
      {"BadChecksumStandby", sim(checksum, Mode::kFault, "rx_checksum")},
      {"BadChecksumArmed", sim(checksum, Mode::kFault, "rx_checksum")},
      {"BadChecksumEngaged", sim(checksum, Mode::kFault, "rx_checksum")},
      {"ErrorPassiveArmed", sim(passive, Mode::kFault, "bus_error")},
      {"ErrorPassiveEngaged", sim(passive, Mode::kFault, "bus_error")},
      {"BusOffStandby", sim(bus_off, Mode::kFault, "bus_error")},
      {"OverrideTorqueArmed", sim(torque, Mode::kStandby, "event=driver_override")},
      {"OverrideTorqueStandby", sim(torque, Mode::kStandby, "")},
      {"OverrideBrakeEngaged", sim(brake, Mode::kStandby, "event=driver_override")},
      {"OverrideAcceleratorEngaged", sim(accel, Mode::kStandby, "event=driver_override")},
      {"NanCommandsEngaged", [](const FaultCell& c) { poisoned_commands(c, "nan"); }},
      {"HugeCommandsEngaged", [](const FaultCell& c) { poisoned_commands(c, "huge"); }},
      {"FutureCommandsEngaged", [](const FaultCell& c) { poisoned_commands(c, "future"); }},
      {"EcuFaultStandby", sim(ecu_fault, Mode::kFault, "ecu_fault")},
      {"EcuFaultArmed", sim(ecu_fault, Mode::kFault, "ecu_fault")},
      {"EcuFaultEngaged", sim(ecu_fault, Mode::kFault, "ecu_fault")},
      {"EcuIgnoresEnableEngaged", sim(ignore_enable, Mode::kFault, "ecu_enable_mismatch")},
      {"ClientKilledArmed", client_killed_armed},
      {"SlowClientEngaged", slow_client},
      {"DdsPartitionEngaged", dds_partition},
      {"ForeignSenderArmed", foreign_sender_armed},
      {"ErrorFramesEngaged", error_frames_engaged},
      {"GarbageGnssEngaged", garbage_gnss},
      {"ZeusdRestartEngaged", zeusd_restart},
      {"DiskFullEngaged", disk_full},
  };
  return table;
}

std::vector<FaultCell> matrix_cells() {
  std::vector<FaultCell> cells;
  for (const FaultCell& c : fault_matrix()) {
    if (c.coverage == Coverage::kMatrix) cells.push_back(c);
  }
  return cells;
}

class FaultMatrix : public ::testing::TestWithParam<FaultCell> {};

TEST_P(FaultMatrix, Cell) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  const FaultCell& cell = GetParam();
  if (const char* bus = std::getenv("ZEUS_ITEST_CAN_BUS");
      bus != nullptr && *bus != '\0' && cell.buses != Buses::kVbusAndVcan) {
    GTEST_SKIP() << cell.id << " runs on vbus only (no fault of the bus, the ECU or the driver)";
  }
  const auto driver = drivers().find(cell.id);
  ASSERT_NE(driver, drivers().end()) << "the matrix names " << cell.id << " but nothing runs it";
  std::printf("%s in %s: expect %s within %d ms; on the bus: %s\n", cell.fault.data(),
              to_string(cell.mode), cell.end.data(), cell.deadline_ms, cell.bus.data());
  if (const std::string note = realtime_note(); !note.empty())
    std::printf("note: %s\n", note.c_str());
  driver->second(cell);
}

INSTANTIATE_TEST_SUITE_P(, FaultMatrix, ::testing::ValuesIn(matrix_cells()),
                         [](const ::testing::TestParamInfo<FaultCell>& cell) {
                           return std::string(cell.param.id);
                         });

// Every runner belongs to a cell of the table (a cell removed from it leaves no dead runner).
TEST(FaultMatrixTable, EveryRunnerHasItsCell) {
  for (const auto& [id, run] : drivers()) {
    const auto cells = matrix_cells();
    EXPECT_TRUE(std::any_of(cells.begin(), cells.end(), [&](const auto& c) { return c.id == id; }))
        << id;
  }
}

}  // namespace
}  // namespace zeus::itest
