// zeus-vehicle-sim as a real process on a real vbus, driven by this test process through the
// daemon's real encoder and decoder, with fault injection over its control socket.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "zeus/can/open_bus.hpp"
#include "zeus/dbc/integrity.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/vehicle_adapter/decoder.hpp"
#include "zeus/vehicle_adapter/encoder.hpp"
#include "zeus/vehicle_adapter/profile.hpp"

extern char** environ;

namespace zeus::sim_vehicle {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
constexpr safety::TimeNs kPeriod = 10'000'000;

class SimProcess {
 public:
  SimProcess(const std::string& bus, const std::filesystem::path& dir,
             std::vector<std::string> extra = {}) {
    control_ = (dir / "control.sock").string();
    state_ = (dir / "state.jsonl").string();
    std::vector<std::string> args = {std::string(ZEUS_BINARY_DIR) + "/bin/zeus-vehicle-sim",
                                     "--bus",
                                     bus,
                                     "--profile",
                                     "zeus_dbw",
                                     "--control",
                                     control_,
                                     "--state-out",
                                     state_,
                                     "--log-level",
                                     "warn"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    while (Clock::now() < deadline && !connect_control()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ~SimProcess() {
    if (fd_ >= 0) ::close(fd_);
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }
  bool ready() const { return pid_ > 0 && fd_ >= 0; }
  pid_t pid() const { return pid_; }
  const std::string& state_path() const { return state_; }

  json request(const json& r) {
    const auto line = r.dump() + "\n";
    if (::write(fd_, line.data(), line.size()) != static_cast<ssize_t>(line.size())) return {};
    std::string reply;
    char c = 0;
    while (::read(fd_, &c, 1) == 1 && c != '\n') reply.push_back(c);
    return json::parse(reply, nullptr, false);
  }

 private:
  bool connect_control() {
    if (!std::filesystem::exists(control_)) return false;
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, control_.c_str(), sizeof(addr.sun_path) - 1);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
      ::close(fd_);
      fd_ = -1;
      return false;
    }
    return true;
  }

  pid_t pid_ = -1;
  int fd_ = -1;
  std::string control_, state_;
};

class SimProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Short: UNIX socket paths (vbus nodes, the control socket) must fit in 108 bytes.
    static int n = 0;
    dir_ = std::filesystem::temp_directory_path() /
           ("zsim" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    std::filesystem::create_directories(dir_);
    ::setenv("ZEUS_VBUS_DIR", (dir_ / "vbus").c_str(), 1);
    auto loaded = vehicle_adapter::load_profile(std::string(ZEUS_SOURCE_DIR) +
                                                "/daemon/profiles/zeus_dbw.yaml");
    ASSERT_TRUE(loaded.ok()) << loaded.error_message();
    profile_ = std::make_unique<vehicle_adapter::SafetyProfile>(std::move(loaded).value());
    auto encoder = vehicle_adapter::ProfileEncoder::create(*profile_, kPeriod);
    ASSERT_TRUE(encoder.ok());
    encoder_ = std::make_unique<vehicle_adapter::ProfileEncoder>(std::move(encoder).value());
    decoder_ = std::make_unique<vehicle_adapter::FeedbackDecoder>(profile_->car);
    bus_ = can::open_bus("vbus:sim");
    sim_ = std::make_unique<SimProcess>("vbus:sim", dir_, extra_args());
    ASSERT_TRUE(sim_->ready()) << "zeus-vehicle-sim did not start";
  }
  void TearDown() override {
    sim_.reset();
    bus_.reset();
    std::filesystem::remove_all(dir_);
  }
  virtual std::vector<std::string> extra_args() const { return {"--initial-gear", "drive"}; }

  struct Sink final : safety::FrameSink {
    can::CanBus* bus = nullptr;
    void send(const dbc::CanFrame& frame) override { bus->send(frame); }
  };

  // Runs the "daemon" side for `duration`: commands at 10 ms, every report decoded. `until`
  // may end it early once the decoded report satisfies it.
  template <class Until>
  bool drive(const safety::Actuation& a, std::chrono::milliseconds duration, Until until) {
    Sink sink;
    sink.bus = bus_.get();
    const auto end = Clock::now() + duration;
    auto next = Clock::now();
    while (Clock::now() < end) {
      if (Clock::now() >= next) {
        encoder_->encode(a, {hal::monotonic_ns(), tick_++}, sink);
        next += std::chrono::milliseconds(10);
      }
      while (auto f = bus_->receive(std::chrono::milliseconds(1))) {
        if (auto e = decoder_->decode(*f, hal::monotonic_ns())) events_.push_back(*e);
      }
      if (until(decoder_->report())) return true;
    }
    return false;
  }
  bool drive(const safety::Actuation& a, std::chrono::milliseconds duration) {
    return drive(a, duration, [](const safety::VehicleReport&) { return false; });
  }

  static safety::Actuation engaged(double steer, double accel) {
    safety::Actuation a;
    a.enable = true;
    a.steer_angle_rad = steer;
    a.accel_mps2 = accel;
    return a;
  }

  std::filesystem::path dir_;
  std::unique_ptr<vehicle_adapter::SafetyProfile> profile_;
  std::unique_ptr<vehicle_adapter::ProfileEncoder> encoder_;
  std::unique_ptr<vehicle_adapter::FeedbackDecoder> decoder_;
  std::unique_ptr<can::CanBus> bus_;
  std::unique_ptr<SimProcess> sim_;
  std::vector<safety::RxEvent> events_;
  std::uint64_t tick_ = 0;
};

TEST_F(SimProcessTest, ReportsArriveAtTheirCyclesWithValidCountersAndChecksums) {
  drive({}, std::chrono::milliseconds(600));
  std::map<std::uint32_t, std::vector<std::uint32_t>> counters;
  for (const auto& e : events_) {
    EXPECT_TRUE(e.checksum_ok);
    counters[e.message].push_back(e.counter);
  }
  ASSERT_EQ(counters.size(), profile_->car.reports.size()) << "every report message must arrive";
  for (const auto& [message, list] : counters) {
    const auto& spec = profile_->car.reports[message];
    const double expected = 600e6 / static_cast<double>(spec.cycle_ns);
    EXPECT_GT(static_cast<double>(list.size()), 0.5 * expected) << spec.name;
    EXPECT_LT(static_cast<double>(list.size()), 1.3 * expected) << spec.name;
    for (std::size_t i = 1; i < list.size(); ++i) {
      ASSERT_EQ(list[i], (list[i - 1] + 1) % 16) << spec.name << " counter at " << i;
    }
  }
}

// CPU seconds (user + system) the process has used so far, from /proc/<pid>/stat.
double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream fields(text.substr(text.rfind(')') + 2));  // after "pid (comm) "
  std::string field;
  double ticks = 0;
  for (int i = 3; fields >> field && i <= 15; ++i) {
    if (i == 14 || i == 15) ticks += std::stod(field);  // utime, stime
  }
  return ticks / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

// Nothing commands the car (no zeusd): the simulator must sleep between its 1 ms ticks, not
// spin. A spinning loop used 40-90% of a core here; sleeping uses a few percent. Load from
// other processes only lowers the share this process gets, so the bound holds under load.
TEST_F(SimProcessTest, IdleBusDoesNotSpinTheCpu) {
  const double before = cpu_seconds(sim_->pid());
  const auto start = Clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const double share = (cpu_seconds(sim_->pid()) - before) / wall;
  EXPECT_LT(share, 0.2) << "zeus-vehicle-sim used " << share * 100 << "% of a core while idle";
}

TEST_F(SimProcessTest, EngageDriveBrakeToStandstillAndPark) {
  ASSERT_TRUE(drive(engaged(0.05, 1.5), std::chrono::milliseconds(3000),
                    [](const safety::VehicleReport& r) { return r.speed_mps > 2.0; }))
      << "the car did not accelerate; speed " << decoder_->report().speed_mps;
  EXPECT_TRUE(decoder_->report().dbw_enabled);
  EXPECT_GT(decoder_->report().steer_angle_rad, 0.01);
  ASSERT_TRUE(drive(engaged(0.0, -2.5), std::chrono::milliseconds(4000),
                    [](const safety::VehicleReport& r) { return r.speed_mps < 0.01; }))
      << "the car did not stop; speed " << decoder_->report().speed_mps;
  auto hold = engaged(0.0, -1.0);
  hold.brake_decel_mps2 = 2.0;
  hold.brake_hold = true;
  hold.gear = safety::Gear::kPark;
  ASSERT_TRUE(drive(hold, std::chrono::milliseconds(2000),
                    [](const safety::VehicleReport& r) { return r.gear == safety::Gear::kPark; }));
  const auto state = sim_->request({{"cmd", "state"}});
  ASSERT_TRUE(state["ok"].get<bool>()) << state.dump();
  EXPECT_EQ(state["state"]["gear"], "park");
  EXPECT_TRUE(state["state"]["standstill"].get<bool>());
  EXPECT_EQ(state["state"]["speed_mps"].get<double>(), 0.0);
  EXPECT_GT(state["state"]["distance_m"].get<double>(), 1.0);
}

TEST_F(SimProcessTest, EcuDropsEnableWhenCommandsStop) {
  ASSERT_TRUE(drive(engaged(0.0, 0.0), std::chrono::milliseconds(2000),
                    [](const safety::VehicleReport& r) { return r.dbw_enabled; }));
  // Silence from the "daemon": listen only.
  const auto start = Clock::now();
  while (Clock::now() - start < std::chrono::milliseconds(600)) {
    while (auto f = bus_->receive(std::chrono::milliseconds(5)))
      decoder_->decode(*f, hal::monotonic_ns());
  }
  EXPECT_FALSE(decoder_->report().dbw_enabled);
  EXPECT_TRUE(decoder_->report().dbw_fault);  // FaultCmdTimeout
  const auto state = sim_->request({{"cmd", "state"}});
  EXPECT_EQ(state["state"]["ecu"]["timeouts"].get<int>(), 1);
}

TEST_F(SimProcessTest, InjectedOverrideDisengagesAndIsReported) {
  ASSERT_TRUE(drive(engaged(0.0, 0.0), std::chrono::milliseconds(2000),
                    [](const safety::VehicleReport& r) { return r.dbw_enabled; }));
  const auto reply =
      sim_->request({{"cmd", "override"}, {"steer_torque_nm", 5.0}, {"duration_s", 0.5}});
  ASSERT_TRUE(reply["ok"].get<bool>()) << reply.dump();
  EXPECT_TRUE(
      drive(engaged(0.0, 0.0), std::chrono::milliseconds(1000), [](const safety::VehicleReport& r) {
        return r.override_steer && !r.dbw_enabled && r.driver_torque_nm > 4.0;
      }));
}

TEST_F(SimProcessTest, SilenceBadCounterAndBadChecksumInjection) {
  drive({}, std::chrono::milliseconds(200));
  ASSERT_TRUE(sim_->request({{"cmd", "silence"}, {"duration_s", 0.4}})["ok"].get<bool>());
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  while (bus_->receive(std::chrono::milliseconds(0))) {
  }
  events_.clear();
  drive({}, std::chrono::milliseconds(250));
  EXPECT_TRUE(events_.empty()) << events_.size() << " frames during silence";
  drive({}, std::chrono::milliseconds(400));
  EXPECT_FALSE(events_.empty()) << "reports did not resume";

  ASSERT_TRUE(
      sim_->request({{"cmd", "bad_checksum"}, {"message", "DBW_SpeedReport"}, {"frames", 3}})["ok"]
          .get<bool>());
  ASSERT_TRUE(
      sim_->request(
              {{"cmd", "bad_counter"}, {"message", "DBW_SteeringReport"}, {"frames", 1}})["ok"]
          .get<bool>());
  drive({}, std::chrono::milliseconds(300));
  int bad_checksums = 0, repeats = 0;
  std::map<std::uint32_t, std::uint32_t> last;
  for (const auto& e : events_) {
    if (!e.checksum_ok) ++bad_checksums;
    if (e.message == 0) {  // DBW_SteeringReport
      if (last.count(0) && e.counter == last[0]) ++repeats;
      last[0] = e.counter;
    }
  }
  EXPECT_EQ(bad_checksums, 3);
  EXPECT_EQ(repeats, 1);
}

}  // namespace
}  // namespace zeus::sim_vehicle

namespace zeus::sim_vehicle {
namespace {

class LockstepSimTest : public SimProcessTest {
 protected:
  std::vector<std::string> extra_args() const override {
    return {"--initial-gear", "drive", "--lockstep"};
  }
};

TEST_F(LockstepSimTest, TimeMovesOnlyOnStepAndFollowsTheCommands) {
  Sink sink;
  sink.bus = bus_.get();
  const auto t0 = sim_->request({{"cmd", "state"}})["state"]["t_s"].get<double>();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(sim_->request({{"cmd", "state"}})["state"]["t_s"].get<double>(), t0);
  json last;
  for (int i = 0; i < 150; ++i) {  // 1.5 s of simulated time, 10 ms per step
    encoder_->encode(engaged(0.0, 1.0), {hal::monotonic_ns(), tick_++}, sink);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // let vbus deliver
    last = sim_->request({{"cmd", "step"}, {"dt_ms", 10}});
    ASSERT_TRUE(last["ok"].get<bool>()) << last.dump();
  }
  const auto& s = last["state"];
  EXPECT_NEAR(s["t_s"].get<double>() - t0, 1.5, 1e-6);
  EXPECT_EQ(s["ecu"]["state"], "enabled");
  // 1 m/s^2 after 80 ms dead time and a 250 ms lag, minus resistance: about 1.1 m/s.
  EXPECT_GT(s["speed_mps"].get<double>(), 0.8);
  EXPECT_LT(s["speed_mps"].get<double>(), 1.5);
  EXPECT_FALSE(sim_->request({{"cmd", "step"}, {"dt_ms", -1}})["ok"].get<bool>());
}

}  // namespace
}  // namespace zeus::sim_vehicle
