// zeusd (vbus + zeus-vehicle-sim) and real zeus_client
// participants on a per-test DDS domain: drive and disengage, a second client rejected,
// replayed and stale commands rejected. (Killing the client: zeusd_vehicle_test's SIGKILL test.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "../mcap/node_mcap.hpp"
#include "support/bench.hpp"
#include "support/test_keys.hpp"
#include "zeus/client/client.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/interface/keys.hpp"
#include "zeus/interface/text.hpp"
#include "zeus/interface/time.hpp"

namespace zeus::itest {
namespace {

using namespace std::chrono_literals;

client::ClientConfig config_for(const Bench& bench, const std::string& name) {
  client::ClientConfig config;
  config.name = name;
  config.dds.domain_id = bench.domain();
  return config;
}

template <typename Pred>
bool eventually(Pred pred, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return pred();
}

// Sends a command every 20 ms on its own thread while alive (the autonomy stack's loop).
class CommandLoop {
 public:
  CommandLoop(client::Client& car, client::Command command) : car_(car), command_(command) {
    thread_ = std::thread([this] {
      while (!stop_) {
        {
          std::lock_guard lock(mutex_);
          car_.send(command_);
        }
        std::this_thread::sleep_for(20ms);
      }
    });
  }
  ~CommandLoop() {
    stop_ = true;
    thread_.join();
  }
  void set(const client::Command& command) {
    std::lock_guard lock(mutex_);
    command_ = command;
  }

 private:
  client::Client& car_;
  std::mutex mutex_;
  client::Command command_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

client::Command make_command(double steer_rad, double accel_mps2,
                             std::optional<client::Gear> gear = std::nullopt) {
  client::Command c;
  c.steer_rad = steer_rad;
  c.accel_mps2 = accel_mps2;
  c.gear = gear;
  return c;
}

// Out of Park needs standstill with the brake held: brake + Drive until the car reports Drive.
client::Command shift_command() {
  client::Command c = make_command(0.0, 0.0, client::Gear::kDrive);
  c.brake_fraction = 0.6;
  return c;
}

bool wait_for_drive(const client::Client& car) {
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < until) {
    const auto s = car.vehicle_state();
    if (s && s->gear == client::Gear::kDrive) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

std::optional<safety::Mode> mode_of(const client::Client& car) {
  const auto s = car.status();
  return s ? std::optional(s->mode) : std::nullopt;
}

TEST(ZeusdLink, ClientArmsEngagesDrivesReceivesStateAndDisengages) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  Bench bench("link_drive");
  client::Client car(config_for(bench, "itest-driver"));
  ASSERT_TRUE(car.wait_for_daemon(10s));
  ASSERT_TRUE(eventually([&] { return car.status().has_value(); }, 5s));
  EXPECT_EQ(mode_of(car), safety::Mode::kStandby);
  {
    CommandLoop loop(car, shift_command());
    std::this_thread::sleep_for(200ms);
    const auto armed = car.arm();
    ASSERT_TRUE(armed.accepted) << armed.reason << "\n" << bench.zeusd().log();
    std::this_thread::sleep_for(100ms);  // commands count only once we hold the lease (armed)
    const auto engaged = car.engage();
    ASSERT_TRUE(engaged.accepted) << engaged.reason << "\n" << bench.zeusd().log();
    ASSERT_TRUE(wait_for_drive(car)) << bench.control().state().dump();
    loop.set(make_command(0.05, 0.6));
    // Vehicle state comes back over DDS and follows the commands.
    EXPECT_TRUE(eventually(
        [&] { return car.vehicle_state() && car.vehicle_state()->speed_mps > 1.0; }, 10s))
        << bench.control().state().dump();
    const auto state = car.vehicle_state();
    ASSERT_TRUE(state.has_value());
    EXPECT_TRUE(state->bywire_enabled);
    EXPECT_EQ(state->gear, client::Gear::kDrive);
    EXPECT_GT(state->steer_rad, 0.01);
    const auto status = car.status();
    ASSERT_TRUE(status.has_value());
    EXPECT_EQ(status->mode, safety::Mode::kEngaged);
    EXPECT_TRUE(status->feedback_complete);
    EXPECT_EQ(status->commander_name, "itest-driver");
    EXPECT_EQ(status->commander_id, car.id());
    EXPECT_GT(status->commands_accepted, 20u);
    EXPECT_GE(status->command_age_s, 0.0);
    EXPECT_LT(status->command_age_s, 0.1);
    EXPECT_DOUBLE_EQ(status->command_timeout_s, 0.1);
    const auto disengaged = car.disengage();
    EXPECT_TRUE(disengaged.accepted) << disengaged.reason;
  }
  // Disengaging brings the car to a stop (SAFE_STOP) and hands back to manual (STANDBY).
  EXPECT_TRUE(eventually([&] { return mode_of(car) == safety::Mode::kStandby; }, 10s))
      << bench.zeusd().log();
  EXPECT_LT(std::abs(bench.control().state().value("speed_mps", 1.0)), 0.05);
}

// The same drive on a secured link: zeusd and the client hold identities made now, zeusd's
// status names the commander by its certificate, and an unsecured client beside it sees no car.
TEST(ZeusdLink, SecuredClientDrivesTheCarAndIsNamedByItsIdentity) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  const TestKeys keys("secured-drive");
  BenchOptions options;
  options.identity = keys.zeusd();
  const auto identity = keys.issue("alice", interface::keys::Role::kCommander);
  {
    Bench bench("link_secured_drive", options);
    EXPECT_NE(bench.zeusd().log().find("security=identity:"), std::string::npos)
        << bench.zeusd().log();
    auto config = config_for(bench, "itest-driver");
    config.dds.identity = identity.string();
    client::Client car(config);
    ASSERT_TRUE(car.wait_for_daemon(15s)) << car.security_diagnosis() << bench.zeusd().log();
    // Beside it, an unsecured zeusctl (its own process: Cyclone secures a domain per process,
    // all participants alike) finds no zeusd.
    ChildProcess unsecured({binary("zeusctl").string(), "--domain", std::to_string(bench.domain()),
                            "--timeout-ms", "2000", "status"},
                           bench.dir() / "unsecured-zeusctl.log");
    {
      CommandLoop loop(car, shift_command());
      std::this_thread::sleep_for(200ms);
      ASSERT_TRUE(car.arm().accepted) << bench.zeusd().log();
      std::this_thread::sleep_for(100ms);
      ASSERT_TRUE(car.engage().accepted) << bench.zeusd().log();
      ASSERT_TRUE(wait_for_drive(car)) << bench.control().state().dump();
      loop.set(make_command(0.05, 0.6));
      EXPECT_TRUE(eventually(
          [&] { return car.vehicle_state() && car.vehicle_state()->speed_mps > 1.0; }, 10s))
          << bench.control().state().dump();
      const auto status = car.status();
      ASSERT_TRUE(status.has_value());
      EXPECT_EQ(status->mode, safety::Mode::kEngaged);
      EXPECT_EQ(status->commander_subject, "alice");
      EXPECT_EQ(status->commander_id, car.id());
      EXPECT_GT(status->commands_accepted, 20u);
      EXPECT_NE(bench.zeusd().log().find("identity 'alice' (calls itself 'itest-driver')"),
                std::string::npos)
          << bench.zeusd().log();
      EXPECT_EQ(unsecured.exit_code(5s), 2) << unsecured.log();
      EXPECT_NE(unsecured.log().find("zeusd not found"), std::string::npos) << unsecured.log();
      EXPECT_TRUE(car.disengage().accepted);
    }
    EXPECT_TRUE(eventually([&] { return mode_of(car) == safety::Mode::kStandby; }, 10s))
        << bench.zeusd().log();
  }
}

// zeusd's MCAP recorder on a secured link joins with zeusd's identity: the recording holds
// zeusd's vehicle state and status, which only an authenticated participant permitted to read
// them receives. The topics and counts are zeusd's own (its stop line); the file is read back
// by the ecosystem's reader where node and npm are installed.
TEST(ZeusdLink, SecuredZeusdRecordsItsStateTopicToMcap) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  const TestKeys keys("secured-mcap");
  BenchOptions options;
  options.identity = keys.zeusd();
  const auto mcap_dir = test_dir("link_secured_mcap") / "mcap";
  options.zeusd_args = {"--record-mcap", mcap_dir.string()};
  std::string log;
  {
    Bench bench("link_secured_mcap", options);
    EXPECT_NE(bench.zeusd().log().find("security=identity:"), std::string::npos)
        << bench.zeusd().log();
    EXPECT_NE(bench.zeusd().log().find("mcap_recording dir=" + mcap_dir.string() +
                                       " security=identity:" + options.identity.string()),
              std::string::npos)
        << bench.zeusd().log();
    std::this_thread::sleep_for(3s);  // state and status are published whether or not a client is
    bench.zeusd().signal(SIGTERM);
    ASSERT_EQ(bench.zeusd().exit_code(20s).value_or(-1), 0) << bench.zeusd().log();
    log = bench.zeusd().log();
  }
  const std::smatch stopped = [&] {
    std::smatch m;
    std::regex_search(
        log, m, std::regex("mcap_recording_stopped messages=(\\d+) files=(\\d+) topics=(\\S+)"));
    return m;
  }();
  ASSERT_FALSE(stopped.empty()) << log;
  const std::string topics = stopped[3].str();
  for (const char* topic : {"rt/zeus/vehicle/state:", "rt/zeus/supervisor/status:"}) {
    const auto at = topics.find(topic);
    ASSERT_NE(at, std::string::npos) << topic << " not recorded: " << topics;
    EXPECT_GT(std::stoul(topics.substr(at + std::strlen(topic))), 10u) << topics;
  }

  std::string why;
  const auto modules = zeus::testing::mcap_node_modules(why);
  if (modules.empty()) {
    std::printf("the recording is not read back: %s\n", why.c_str());
    return;
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(mcap_dir))
    if (entry.path().extension() == ".mcap") files.push_back(entry.path());
  ASSERT_FALSE(files.empty()) << "no .mcap in " << mcap_dir;
  std::string report;
  ASSERT_EQ(zeus::testing::check_mcap(modules, files, mcap_dir / "check.json", report), 0)
      << report;
  const auto summary = nlohmann::json::parse(report);
  EXPECT_GT(summary["topics"].value("rt/zeus/vehicle/state", 0), 10) << report;
}

// zeus-record on a secured car: with an observer identity it records zeusd's state and status;
// beside it an unsecured zeus-record (its own process, so its own unsecured participant)
// records none of them, and an identity directory that holds no identity is refused, named,
// before anything is recorded.
TEST(ZeusdLink, ZeusRecordRecordsASecuredCarOnlyWithAnIdentity) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries() +
                         (binary("zeus-record").empty() ? " zeus-record" : ""));
  const TestKeys keys("secured-record");
  BenchOptions options;
  options.identity = keys.zeusd();
  const auto logger = keys.issue("logger", interface::keys::Role::kObserver);
  const auto nobody = keys.dir() / "identities" / "nobody";
  {
    Bench bench("link_secured_record", options);
    const auto dir = bench.dir();
    const std::string domain = std::to_string(bench.domain());
    const auto record = [&](const std::string& name, std::vector<std::string> extra) {
      std::vector<std::string> argv{binary("zeus-record").string(),
                                    (dir / name).string(),
                                    "--domain",
                                    domain,
                                    "--duration",
                                    "4"};
      argv.insert(argv.end(), extra.begin(), extra.end());
      return std::make_unique<ChildProcess>(argv, dir / (name + ".log"));
    };
    const auto secured = record("secured", {"--identity", logger.string()});
    const auto unsecured = record("unsecured", {});
    const auto refused = record("refused", {"--identity", nobody.string()});
    const auto count_of = [](const std::string& log, const std::string& topic) {
      std::smatch m;
      return std::regex_search(log, m, std::regex("(^|\\n)" + topic + " +(\\d+)\\n"))
                 ? std::stol(m[2].str())
                 : 0L;
    };
    ASSERT_EQ(secured->exit_code(30s).value_or(-1), 0) << secured->log();
    EXPECT_GT(count_of(secured->log(), "rt/zeus/vehicle/state"), 10) << secured->log();
    EXPECT_GT(count_of(secured->log(), "rt/zeus/supervisor/status"), 10) << secured->log();
    ASSERT_EQ(unsecured->exit_code(30s).value_or(-1), 0) << unsecured->log();
    EXPECT_EQ(count_of(unsecured->log(), "rt/zeus/vehicle/state"), 0) << unsecured->log();
    EXPECT_EQ(count_of(unsecured->log(), "rt/zeus/supervisor/status"), 0) << unsecured->log();
    EXPECT_NE(refused->exit_code(30s).value_or(0), 0) << refused->log();
    EXPECT_NE(refused->log().find("identity " + nobody.string() + ": "), std::string::npos)
        << refused->log();
    EXPECT_EQ(refused->log().find("messages,"), std::string::npos) << refused->log();
  }
}

TEST(ZeusdLink, ASecondClientsCommandsAreRejected) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  Bench bench("link_second");
  auto commander = bench.start_commander("holder", {"--pattern", "hold", "--accel", "0.3"});
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kEngaged, 15s)) << bench.zeusd().log();
  client::Client intruder(config_for(bench, "intruder"));
  ASSERT_TRUE(intruder.wait_for_daemon(10s));
  ASSERT_TRUE(eventually([&] { return intruder.status().has_value(); }, 5s));
  const auto before = intruder.status()->rejected_not_commander;
  for (int i = 0; i < 20; ++i) {
    intruder.send(make_command(-0.3, -3.0));
    std::this_thread::sleep_for(10ms);
  }
  const auto arm = intruder.engage();
  EXPECT_FALSE(arm.accepted);
  EXPECT_FALSE(arm.reason.empty());
  ASSERT_TRUE(
      eventually([&] { return intruder.status()->rejected_not_commander >= before + 20; }, 3s))
      << intruder.status()->rejected_not_commander;
  const auto status = intruder.status();
  EXPECT_EQ(status->mode, safety::Mode::kEngaged);  // the holder still drives
  EXPECT_EQ(status->commander_name, "holder");
  EXPECT_NE(status->last_rejection.find(intruder.id()), std::string::npos)
      << status->last_rejection;
  // None of the intruder's steering reached the bus: every command frame stayed >= 0 rad
  // (the holder commands straight ahead).
  for (const auto& s : bench.probe().signal("DBW_SteeringCmd", "SteerAngleCmd")) {
    ASSERT_GT(s.value, -0.01);
  }
}

interface::Command wire_command(const client::Client& car, std::uint64_t sequence,
                                std::int64_t stamp_ns) {
  interface::Command c {};
  c.header.stamp = interface::to_time(stamp_ns);
  interface::set_text(c.commander_name, std::string("itest-replay"));
  c.sequence_number = sequence;
  c.steer_rad = 0.2;
  c.accel_mps2 = 0.0;
  c.gear = interface::kGearUnchanged;
  (void)car;
  return c;
}

TEST(ZeusdLink, ReplayedAndStaleCommandsAreRejected) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  Bench bench("link_replay");
  client::Client car(config_for(bench, "itest-replay"));
  ASSERT_TRUE(car.wait_for_daemon(10s));
  CommandLoop loop(car, shift_command());
  std::this_thread::sleep_for(200ms);
  ASSERT_TRUE(car.arm().accepted) << bench.zeusd().log();
  std::this_thread::sleep_for(100ms);  // commands count only once we hold the lease (armed)
  ASSERT_TRUE(car.engage().accepted) << bench.zeusd().log();
  ASSERT_TRUE(wait_for_drive(car)) << bench.control().state().dump();
  loop.set(make_command(0.0, 0.3));
  ASSERT_TRUE(
      eventually([&] { return car.status() && car.status()->mode == safety::Mode::kEngaged; }, 3s));
  const auto before = *car.status();

  // A replay: a sequence number already used (1 was the loop's first command).
  EXPECT_TRUE(car.send_wire(wire_command(car, 1, hal::realtime_ns())));
  // Stale: a new sequence number but stamped a second ago.
  EXPECT_TRUE(car.send_wire(
      wire_command(car, car.next_sequence() + 1000, hal::realtime_ns() - 1'000'000'000)));
  ASSERT_TRUE(eventually(
      [&] {
        const auto s = car.status();
        return s->rejected_replayed > before.rejected_replayed &&
               s->rejected_stale > before.rejected_stale;
      },
      3s))
      << car.status()->last_rejection;
  // Neither reached the actuators (both asked for 0.2 rad), and the car is still engaged.
  for (const auto& s : bench.probe().signal("DBW_SteeringCmd", "SteerAngleCmd")) {
    ASSERT_LT(std::abs(s.value), 0.01);
  }
  EXPECT_EQ(mode_of(car), safety::Mode::kEngaged);
}

// A stack started together with zeusd: while one report message has not been heard zeusd
// refuses to arm, and wait_for_vehicle() is how a client waits for that instead of retrying.
TEST(ZeusdLink, ClientWaitsUntilZeusdHasHeardTheCar) {
  ZEUS_SKIP_UNLESS_BUILT(Bench::missing_binaries());
  BenchOptions options;
  options.sim_requests = {
      {{"cmd", "silence"}, {"message", "DBW_SteeringReport"}, {"duration_s", 4.0}}};
  options.wait_for_feedback = false;
  Bench bench("link_wait_for_car", options);
  client::Client car(config_for(bench, "itest-early"));
  ASSERT_TRUE(car.wait_for_daemon(10s));
  ASSERT_TRUE(eventually([&] { return car.status().has_value(); }, 3s));
  EXPECT_FALSE(car.status()->feedback_complete);
  EXPECT_FALSE(car.wait_for_vehicle(300ms));
  const auto early = car.arm();
  EXPECT_FALSE(early.accepted);
  EXPECT_NE(early.reason.find("no vehicle feedback"), std::string::npos) << early.reason;

  ASSERT_TRUE(car.wait_for_vehicle(10s)) << bench.zeusd().log();
  EXPECT_TRUE(bench.zeusd().wait_for_log("feedback_complete report_messages=", 1s));
  EXPECT_TRUE(car.arm().accepted) << bench.zeusd().log();
}

}  // namespace
}  // namespace zeus::itest
