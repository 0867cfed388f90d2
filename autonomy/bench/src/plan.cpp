#include "zeus/bench/plan.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "zeus/bench/resources.hpp"
#include "zeus/hal/config_error.hpp"
#include "zeus/interface/transforms.hpp"

namespace zeus::bench {

namespace {

// zeusd, the simulated car and the commanding client: what the safety core times.
constexpr int kTimedNice = -10;
constexpr int kZeusdRealtimePriority = 20;
constexpr int kZeusSimRealtimePriority = 15;

bool built(const Paths& paths, const std::string& exe) {
  std::error_code ec;
  return std::filesystem::is_regular_file(paths.bin / exe, ec);
}

struct SensorPorts {
  std::uint16_t gnss, lidar, position, camera;
};

// The base's when given, else ones the kernel has free right now.
SensorPorts sensor_ports(const BenchOptions& o) {
  if (o.port_base)
    return {*o.port_base, static_cast<std::uint16_t>(*o.port_base + 1),
            static_cast<std::uint16_t>(*o.port_base + 2),
            static_cast<std::uint16_t>(*o.port_base + 3)};
  return {free_port(Proto::kTcp), free_port(Proto::kUdp), free_port(Proto::kUdp),
          free_port(Proto::kTcp)};
}

// zeusd's drivers for the sensors zeus-sim serves, on the ports it was given.
std::string drivers_for(const SensorPorts& ports, const BenchRig& rig) {
  std::string drivers;
  drivers += fmt::format(
      "  - {{name: gnss, kind: gnss, uri: \"tcp:127.0.0.1:{}\", expected_rate_hz: 10, reaction: "
      "slow}}\n",
      ports.gnss);
  drivers += fmt::format(
      "  - {{name: lidar, kind: lidar, uri: \"udp:127.0.0.1:{}?position={}\", expected_rate_hz: "
      "{:g}, model: {}{}, reaction: safe_stop}}\n",
      ports.lidar, ports.position, rig.lidar_rate_hz, rig.lidar_model,
      rig.lidar_calibration ? fmt::format(", calibration: \"{}\"", rig.lidar_calibration->string())
                            : "");
  drivers += fmt::format(
      "  - {{name: front, kind: camera, uri: \"mjpeg:http://127.0.0.1:{}/stream.mjpg\", "
      "expected_rate_hz: {:g}, jpeg: true, reaction: warn}}\n",
      ports.camera, rig.camera_rate_hz);
  return drivers;
}

// The sensors' mounts as the simulator has them, for zeusd's rt/tf_static: the vehicle is
// base_link, each sensor's frame is its driver's frame_id (the driver's name).
std::string transforms_for(const BenchRig& rig) {
  std::string out;
  const std::pair<const char*, const BenchRig::Matrix*> mounts[] = {
      {"lidar", &rig.vehicle_from_lidar},
      {"front", &rig.vehicle_from_camera},
      {"gnss", &rig.vehicle_from_gnss}};
  for (const auto& [child, matrix] : mounts) {
    const auto t = interface::Transform::from_matrix(*matrix);
    const auto& p = t.translation_m;
    const auto& q = t.rotation_xyzw;
    out += fmt::format(
        "  - {{parent: base_link, child: {}, translation_m: [{:.17g}, {:.17g}, {:.17g}], "
        "rotation_xyzw: [{:.17g}, {:.17g}, {:.17g}, {:.17g}]}}\n",
        child, p[0], p[1], p[2], q[0], q[1], q[2], q[3]);
  }
  return out;
}

// The autonomy client of each kind, or nullopt when its executable is not built. A new kind is
// one more case here and one in ClientKind.
struct ClientChoice {
  ChildSpec spec;
  std::string words;
};
std::optional<ClientChoice> client_spec(const BenchOptions& o, const Paths& paths, const Plan& plan,
                                        const BenchScenario& scenario,
                                        const std::filesystem::path& route_file) {
  const auto exe = [&](const std::string& name) { return (paths.bin / name).string(); };
  std::vector<std::string> env;
  if (plan.keys) env.push_back("ZEUS_IDENTITY=" + plan.keys->client.string());
  switch (o.client) {
    case ClientKind::kRoute: {
      if (!built(paths, "zeus-example-route-follower")) return std::nullopt;
      // zeus-sim's GNSS follows the car: the follower localises from zeusd's GNSS stream.
      ChildSpec spec{"autonomy",
                     {exe("zeus-example-route-follower"), "--route", route_file.string(),
                      "--localization", "gnss", "--supervisor-socket", plan.stop_socket.string()},
                     Role::kClient,
                     true,
                     kTimedNice,
                     env};
      return ClientChoice{std::move(spec),
                          fmt::format("zeus-example-route-follower drives the route of {} "
                                      "(GNSS through zeusd, pure pursuit, speed PI)",
                                      scenario.file.filename().string())};
    }
    case ClientKind::kSine: {
      if (!built(paths, "zeus-example-sine")) return std::nullopt;
      ChildSpec spec{"autonomy", {exe("zeus-example-sine")}, Role::kClient, true, kTimedNice, env};
      return ClientChoice{std::move(spec),
                          "zeus-example-sine arms, engages, steers a 0.2 Hz sine for 20 s, "
                          "disengages"};
    }
    case ClientKind::kReference: {
      if (!built(paths, "zeus-autonomy")) return std::nullopt;
      // The drivers are named as it expects (gnss, lidar, front with JPEG frames).
      ChildSpec spec{"autonomy",
                     {exe("zeus-autonomy"), "--scenario", scenario.file.string(),
                      "--supervisor-socket", plan.stop_socket.string()},
                     Role::kClient,
                     true,
                     kTimedNice,
                     env};
      return ClientChoice{std::move(spec),
                          fmt::format("zeus-autonomy drives the route of {} (perception, "
                                      "tracking, A*, velocity planning, NMPC)",
                                      scenario.file.filename().string())};
    }
    case ClientKind::kNone:
      return std::nullopt;
  }
  return std::nullopt;
}

// Runs one zeusctl command to its end, its output appended to `log`.
void run_zeusctl(const Paths& paths, const std::vector<std::string>& args,
                 const std::filesystem::path& log) {
  std::vector<std::string> argv{(paths.bin / "zeusctl").string()};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c_argv;
  for (auto& a : argv) c_argv.push_back(a.data());
  c_argv.push_back(nullptr);
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0600);
  if (log_fd < 0) throw hal::ConfigError("cannot write " + log.string());
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    ::execv(c_argv[0], c_argv.data());
    ::_exit(127);
  }
  ::close(log_fd);
  int status = 0;
  if (pid < 0 || ::waitpid(pid, &status, 0) != pid || !WIFEXITED(status) ||
      WEXITSTATUS(status) != 0) {
    std::string command;
    for (const auto& a : args) command += " " + a;
    throw hal::ConfigError(fmt::format("--secure: `zeusctl{}` failed ({}); its output:\n{}",
                                       command, describe_status(status), tail_of(log, 12)));
  }
}

}  // namespace

BenchKeys make_bench_keys(const Paths& paths, const std::filesystem::path& dir) {
  if (!built(paths, "zeusctl"))
    throw hal::ConfigError("--secure: zeusctl is not built, so no key set can be made");
  const auto log = paths.run_dir / "keys.log";
  // A bench's keys live as long as the run: a day is plenty.
  run_zeusctl(paths, {"keys", "init", dir.string(), "--days", "2"}, log);
  const std::pair<const char*, const char*> identities[] = {
      {"zeusd", "zeusd"}, {"bench_client", "commander"}, {"bench_view", "observer"}};
  for (const auto& [name, role] : identities)
    run_zeusctl(paths, {"keys", "issue", name, "--ca", dir.string(), "--role", role, "--days", "1"},
                log);
  return {dir / "identities/zeusd", dir / "identities/bench_client", dir / "identities/bench_view"};
}

std::string can_interface_problem(const std::string& interface) {
  std::error_code ec;
  if (!std::filesystem::exists("/sys/class/net/" + interface, ec)) {
    const bool kernel_can = std::filesystem::exists("/proc/net/can", ec);
    return fmt::format(
        "no network interface {} ({}; make one with `ip link add dev {} type vcan && ip link set "
        "{} up`, "
        "or leave --can out to use a vbus)",
        interface,
        kernel_can ? "the kernel has CAN"
                   : "this kernel has no CAN support loaded (/proc/net/can is missing; try "
                     "`modprobe vcan`)",
        interface, interface);
  }
  std::ifstream type("/sys/class/net/" + interface + "/type");
  int arphrd = 0;
  type >> arphrd;
  if (arphrd != 280)
    return fmt::format("{} is not a CAN interface (ARPHRD type {})", interface, arphrd);
  std::ifstream flags("/sys/class/net/" + interface + "/flags");
  unsigned value = 0;
  flags >> std::hex >> value;
  if ((value & 0x1) == 0)
    return fmt::format("{} is down (`ip link set {} up`)", interface, interface);
  return "";
}

Plan make_plan(const BenchOptions& o, const Paths& paths, std::uint32_t domain,
               const std::string& bus_name, const BenchScenario& scenario,
               const std::filesystem::path& route_file, const std::optional<BenchKeys>& keys) {
  Plan plan;
  plan.domain = domain;
  plan.keys = keys;
  plan.bus_uri = o.can.empty() ? "vbus:" + bus_name : "socketcan:" + o.can;
  plan.stop_socket = paths.run_dir / "zeusd.sock";
  const auto exe = [&](const std::string& name) { return (paths.bin / name).string(); };

  // zeusd's control loop and DDS receive threads at SCHED_FIFO where the machine allows it, so
  // a loaded machine does not stall the safety core into a safe stop (zeusd refuses to start
  // with a priority it cannot have, so only where a probe showed it can); zeus-sim's car thread
  // just below it, since zeusd judges its reports' timing (its LIDAR at 5, camera normal).
  plan.realtime = realtime_permitted();
  plan.sim_realtime_priority = kZeusSimRealtimePriority;

  // One world behind the car and every sensor: zeus-sim, on the bus and four sensor ports.
  const SensorPorts ports = sensor_ports(o);
  std::string drivers, transforms;
  if (built(paths, "zeus-sim")) {
    plan.truth = paths.run_dir / "truth.jsonl";
    plan.sim_control = paths.run_dir / "sim.sock";
    plan.judge_json = paths.run_dir / "judge.json";
    std::vector<std::string> argv{exe("zeus-sim"),
                                  "--scenario",
                                  scenario.file.string(),
                                  "--bus",
                                  plan.bus_uri,
                                  "--profile",
                                  o.profile,
                                  "--gnss",
                                  fmt::format("tcp-listen:127.0.0.1:{}", ports.gnss),
                                  "--lidar-data",
                                  fmt::format("127.0.0.1:{}", ports.lidar),
                                  "--lidar-position",
                                  fmt::format("127.0.0.1:{}", ports.position),
                                  "--camera-port",
                                  std::to_string(ports.camera),
                                  "--control",
                                  plan.sim_control.string(),
                                  "--judge-json",
                                  plan.judge_json.string(),
                                  "--state-out",
                                  plan.truth.string(),
                                  "--state-rate-hz",
                                  "20"};
    if (!o.rig.empty()) argv.insert(argv.end(), {"--rig", o.rig.string()});
    if (o.lockstep) argv.insert(argv.end(), {"--clock", "lockstep", "--step-ms", "10"});
    if (plan.realtime)
      argv.insert(argv.end(), {"--realtime-priority", std::to_string(kZeusSimRealtimePriority)});
    // zeus-sim runs the simulated car, whose timing the safety core judges.
    plan.devices.push_back({"zeus-sim", std::move(argv), Role::kDevice, false, kTimedNice, {}});
    drivers = drivers_for(ports, scenario.rig);
    transforms = transforms_for(scenario.rig);
  } else {
    plan.missing.push_back("zeus-sim is not built: no simulated car or sensors, no sensor drivers");
  }

  if (built(paths, "zeusd")) {
    const auto config = paths.run_dir / "zeusd.yaml";
    // Unsecured, anyone on the bench's loopback domain may command (docs/security.md); with
    // --secure zeusd has its identity and only the bench's commander identity may.
    const std::string security = keys ? fmt::format("  identity: {}\n", keys->zeusd.string())
                                      : std::string("  unsecured_anyone_may_command: true\n");
    plan.zeusd_config = fmt::format(
        "# Generated by zeus-bench; defaults documented in daemon/config/zeusd.yaml.\n"
        "vehicle:\n  profile: {}\n"
        "can:\n  bus: {}\n"
        "control:\n  realtime_priority: {}\n"
        "link:\n  domain_id: {}\n  stop_socket: {}\n{}"
        "recording:\n  directory: {}\n{}"
        "drivers:\n{}{}",
        (paths.source / "daemon/profiles" / (o.profile + ".yaml")).string(), plan.bus_uri,
        plan.realtime ? kZeusdRealtimePriority : 0, domain, plan.stop_socket.string(), security,
        paths.run_dir.string(),
        o.record.empty() ? "" : fmt::format("  path: {}\n", o.record.string()),
        drivers.empty() ? "  []\n" : drivers,
        transforms.empty() ? "" : "transforms:\n" + transforms);
    plan.zeusd = {"zeusd",           {exe("zeusd"), "--config", config.string()},
                  Role::kSupervisor, false,
                  kTimedNice,        {}};
  } else {
    plan.missing.push_back("zeusd is not built: nothing owns the bus");
  }

  if (o.client == ClientKind::kNone) return plan;
  auto client =
      built(paths, "zeusd") ? client_spec(o, paths, plan, scenario, route_file) : std::nullopt;
  if (client) {
    plan.client = std::move(client->spec);
    plan.client_words = std::move(client->words);
  } else {
    plan.missing.push_back(fmt::format("the {} client or zeusd is not built: no autonomy client",
                                       to_string(o.client)));
  }
  return plan;
}

}  // namespace zeus::bench
