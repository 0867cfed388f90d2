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
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <regex>
#include <thread>

#include "support/bench.hpp"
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
