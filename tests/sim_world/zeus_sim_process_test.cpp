// zeus-sim as a process: in lockstep the same scenario gives the same judge JSON byte for byte;
// a bad scenario or a port in use is an error naming the place, with exit status 2.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "support/child_process.hpp"
#include "support/sim_control.hpp"
#include "zeus/interface/dds_config.hpp"
#include "zeus/interface/endpoint.hpp"
#include "zeus/interface/qos.hpp"
#include "zeus/interface/time.hpp"
#include "zeus/interface/topics.hpp"
#include "zeus/testing/dds_domain.hpp"

namespace zeus::itest {
namespace {

using namespace std::chrono_literals;

const std::filesystem::path kTown =
    std::filesystem::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data/town.osm";

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::filesystem::path write_scenario(const std::filesystem::path& dir, const std::string& body) {
  const auto path = dir / "scenario.yaml";
  std::ofstream(path) << "map: " << kTown.string() << "\n" << body;
  return path;
}

// A drive a pedal makes: accelerate, coast, brake, past a pedestrian who crosses as the car
// comes, through a GNSS outage and a LIDAR that stops for a second.
const char* kPedalDrive = R"(seed: 11
start: {x: -60, y: -1.75, yaw_deg: 0, gear: drive}
route: [[-60, -1.75], [-20, -1.75]]
actors:
  - {kind: pedestrian, name: walker, path: [[-30, -6], [-30, 6]], trigger_distance_m: 20}
  - {kind: box, name: kerb, position: [-40, -5.5]}
faults:
  - {t_s: 0, kind: driver_override, accel_pedal_pct: 35, duration_s: 4}
  - {t_s: 6, kind: driver_override, brake_pedal_pct: 40, duration_s: 3}
  - {t_s: 2, kind: gnss_outage, duration_s: 2}
  - {t_s: 3, kind: sensor_stop, sensor: lidar, duration_s: 1}
)";

int run_sim(const std::filesystem::path& dir, const std::string& name,
            const std::vector<std::string>& args, std::string* log = nullptr) {
  std::vector<std::string> argv = {binary("zeus-sim").string(), "--bus",
                                   "vbus:" + unique_bus_name(name)};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess sim(argv, dir / (name + ".log"));
  const auto code = sim.exit_code(120s);
  if (log) *log = sim.log();
  return code.value_or(-1000);
}

TEST(ZeusSimProcess, LockstepGivesTheSameJudgeJsonTwice) {
  if (binary("zeus-sim").empty()) GTEST_SKIP() << "zeus-sim is not built";
  const auto dir = test_dir("zeus-sim-lockstep");
  const auto scenario = write_scenario(dir, kPedalDrive);
  std::string json[2];
  for (int run = 0; run < 2; ++run) {
    const auto out = dir / ("judge" + std::to_string(run) + ".json");
    std::string log;
    ASSERT_EQ(run_sim(dir, "run" + std::to_string(run),
                      {"--scenario", scenario.string(), "--clock", "lockstep", "--duration", "10",
                       "--gnss", "tcp-listen:127.0.0.1:0", "--lidar-data", "127.0.0.1:9",
                       "--lidar-position", "127.0.0.1:9", "--camera-port", "none", "--judge-json",
                       out.string()},
                      &log),
              0)
        << log;
    json[run] = slurp(out);
    EXPECT_NE(log.find("judge summary"), std::string::npos) << log;
  }
  EXPECT_EQ(json[0], json[1]);
  // The drive happened: the car moved several metres and the run lasted its 10 s.
  EXPECT_NE(json[0].find("\"duration_s\": 10.0"), std::string::npos) << json[0];
  EXPECT_EQ(json[0].find("\"distance_m\": 0.0,"), std::string::npos) << json[0];
}

TEST(ZeusSimProcess, ABadScenarioIsReportedAtItsPlace) {
  if (binary("zeus-sim").empty()) GTEST_SKIP() << "zeus-sim is not built";
  const auto dir = test_dir("zeus-sim-bad-scenario");
  const auto scenario =
      write_scenario(dir, "start: {x: 0, y: 0}\nactors:\n  - {kind: deer, name: d, speed: 3}\n");
  std::string log;
  EXPECT_EQ(run_sim(dir, "bad", {"--scenario", scenario.string(), "--clock", "lockstep"}, &log), 2);
  EXPECT_NE(log.find(scenario.string() + ":4:"), std::string::npos) << log;
  EXPECT_NE(log.find("actors[0]"), std::string::npos) << log;
}

TEST(ZeusSimProcess, ATakenCameraPortIsAnErrorNamingIt) {
  if (binary("zeus-sim").empty()) GTEST_SKIP() << "zeus-sim is not built";
  const auto dir = test_dir("zeus-sim-port-taken");
  const int holder = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(holder, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(::listen(holder, 1), 0);
  socklen_t length = sizeof address;
  ::getsockname(holder, reinterpret_cast<sockaddr*>(&address), &length);
  const std::string port = std::to_string(ntohs(address.sin_port));
  const auto scenario = write_scenario(dir, "start: {x: -60, y: -1.75}\n");
  std::string log;
  EXPECT_EQ(run_sim(dir, "taken",
                    {"--scenario", scenario.string(), "--clock", "lockstep", "--duration", "1",
                     "--gnss", "none", "--lidar-data", "none", "--camera-port", port},
                    &log),
            2);
  EXPECT_NE(log.find("127.0.0.1:" + port + ": Address already in use"), std::string::npos) << log;
  ::close(holder);
}

TEST(ZeusSimProcess, StepsOnRequestAndPublishesGroundTruthForEvaluation) {
  if (binary("zeus-sim").empty()) GTEST_SKIP() << "zeus-sim is not built";
  const auto dir = test_dir("zeus-sim-ground-truth");
  const auto scenario = write_scenario(dir, kPedalDrive);
  zeus::testing::DdsDomainLease domain;
  const std::string domain_env = "ZEUS_DDS_DOMAIN=" + std::to_string(domain.id());
  ChildProcess sim(
      {binary("zeus-sim").string(), "--bus", "vbus:" + unique_bus_name("truth"), "--scenario",
       scenario.string(), "--clock", "lockstep", "--control", (dir / "sim.sock").string(),
       "--ground-truth", "--gnss", "none", "--lidar-data", "none", "--camera-port", "none"},
      dir / "sim.log", {domain_env});
  SimControl control(dir / "sim.sock", 10s);
  interface::Entity participant(interface::create_participant({domain.id(), {}, {}}));
  const auto qos = interface::state_qos();
  interface::Reader<interface::GroundTruth> truth(participant.get(),
                                                  interface::topics::kEvalGroundTruth, qos.get());
  // Nothing moves until asked: the time stays at 0 however long the test waits.
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(control.state().value("t_s", -1.0), 0.0) << sim.log();
  for (int i = 0; i < 50; ++i) {
    const auto reply = control.request({{"cmd", "step"}, {"dt_ms", 100}});
    ASSERT_TRUE(reply.value("ok", false)) << reply.dump();
  }
  const auto state = control.state();
  EXPECT_NEAR(state.value("t_s", 0.0), 5.0, 1e-9);
  // The last sample: the car where the simulator says, both actors, every signal.
  double x = 0, stamp_s = 0;
  std::size_t actors = 0, lights = 0;
  std::string first_actor;
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < until && stamp_s < 4.9) {
    truth.take([&](const interface::GroundTruth& g, const dds_sample_info_t&) {
      x = g.x_m;
      stamp_s = static_cast<double>(interface::to_ns(g.header.stamp)) * 1e-9;
      actors = g.actors._length;
      lights = g.lights._length;
      if (g.actors._length > 0) first_actor = g.actors._buffer[0].name;
    });
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_NEAR(stamp_s, 5.0, 0.11) << sim.log();
  EXPECT_NEAR(x, state.value("x_m", 0.0), 0.5);
  EXPECT_GT(x, -60 + 2);
  EXPECT_EQ(actors, 2u);
  EXPECT_EQ(first_actor, "walker");
  EXPECT_GE(lights, 8u);
  EXPECT_TRUE(control.request({{"cmd", "quit"}}).value("ok", false));
  EXPECT_EQ(sim.exit_code(10s), 0) << sim.log();
}

}  // namespace
}  // namespace zeus::itest
