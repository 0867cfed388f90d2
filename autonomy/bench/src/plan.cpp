#include "zeus/bench/plan.hpp"

#include <fmt/format.h>

#include <fstream>

#include "zeus/bench/resources.hpp"

namespace zeus::bench {

namespace {

// zeusd, the simulated car and the commanding client: what the safety core times.
constexpr int kTimedNice = -10;
constexpr int kZeusdRealtimePriority = 20;

bool built(const Paths& paths, const std::string& exe) {
  std::error_code ec;
  return std::filesystem::is_regular_file(paths.bin / exe, ec);
}

}  // namespace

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
               const std::string& bus_name, const std::filesystem::path& route_file) {
  Plan plan;
  plan.domain = domain;
  plan.bus_uri = o.can.empty() ? "vbus:" + bus_name : "socketcan:" + o.can;
  plan.truth = paths.run_dir / "truth.jsonl";
  plan.stop_socket = paths.run_dir / "zeusd.sock";
  const auto exe = [&](const std::string& name) { return (paths.bin / name).string(); };

  // Four sensor ports: the base's when given, else ones the kernel has free right now.
  std::uint16_t gnss_port, lidar_port, position_port, camera_port;
  if (o.port_base) {
    gnss_port = *o.port_base;
    lidar_port = static_cast<std::uint16_t>(*o.port_base + 1);
    position_port = static_cast<std::uint16_t>(*o.port_base + 2);
    camera_port = static_cast<std::uint16_t>(*o.port_base + 3);
  } else {
    gnss_port = free_port(Proto::kTcp);
    lidar_port = free_port(Proto::kUdp);
    position_port = free_port(Proto::kUdp);
    camera_port = free_port(Proto::kTcp);
  }

  std::string drivers;
  if (built(paths, "zeus-vehicle-sim")) {
    plan.devices.push_back({"vehicle-sim",
                            {exe("zeus-vehicle-sim"), "--bus", plan.bus_uri, "--profile", o.profile,
                             "--state-out", plan.truth.string(), "--state-rate-hz", "20"},
                            Role::kDevice,
                            false,
                            kTimedNice});
  } else {
    plan.missing.push_back("zeus-vehicle-sim is not built: no simulated car on the bus");
  }
  if (built(paths, "zeus-gnss-sim")) {
    plan.devices.push_back(
        {"gnss-sim",
         {exe("zeus-gnss-sim"), "--output", fmt::format("tcp-listen:127.0.0.1:{}", gnss_port)},
         Role::kDevice});
    drivers += fmt::format(
        "  - {{name: gnss, kind: gnss, uri: \"tcp:127.0.0.1:{}\", expected_rate_hz: 10, reaction: "
        "slow}}\n",
        gnss_port);
  } else {
    plan.missing.push_back("zeus-gnss-sim is not built: no simulated GNSS, no GNSS driver");
  }
  if (built(paths, "zeus-lidar-sim")) {
    plan.devices.push_back({"lidar-sim",
                            {exe("zeus-lidar-sim"), "--model", "vlp16", "--data",
                             fmt::format("127.0.0.1:{}", lidar_port), "--position",
                             fmt::format("127.0.0.1:{}", position_port)},
                            Role::kDevice});
    drivers += fmt::format(
        "  - {{name: lidar, kind: lidar, uri: \"udp:127.0.0.1:{}?position={}\", expected_rate_hz: "
        "10, "
        "model: vlp16, reaction: safe_stop}}\n",
        lidar_port, position_port);
  } else {
    plan.missing.push_back("zeus-lidar-sim is not built: no simulated LIDAR, no LIDAR driver");
  }
  if (built(paths, "zeus-camera-sim")) {
    plan.devices.push_back({"camera-sim",
                            {exe("zeus-camera-sim"), "--port", std::to_string(camera_port)},
                            Role::kDevice});
    drivers += fmt::format(
        "  - {{name: front, kind: camera, uri: \"mjpeg:http://127.0.0.1:{}/stream.mjpg\", "
        "expected_rate_hz: 20, "
        "jpeg: true, reaction: warn}}\n",
        camera_port);
  } else {
    plan.missing.push_back("zeus-camera-sim is not built: no simulated camera, no camera driver");
  }

  // zeusd's control loop and DDS receive threads at SCHED_FIFO where the machine allows it, so
  // a loaded machine does not stall the safety core into a safe stop (zeusd refuses to start
  // with a priority it cannot have, so only where a probe showed it can).
  plan.realtime = realtime_permitted();
  if (built(paths, "zeusd")) {
    const auto config = paths.run_dir / "zeusd.yaml";
    plan.zeusd_config = fmt::format(
        "# Generated by zeus-bench; defaults documented in daemon/config/zeusd.yaml.\n"
        "vehicle:\n  profile: {}\n"
        "can:\n  bus: {}\n"
        "control:\n  realtime_priority: {}\n"
        "link:\n  domain_id: {}\n  stop_socket: {}\n"
        // The bench is unsecured on loopback (docs/security.md).
        "  unsecured_anyone_may_command: true\n"
        "recording:\n  directory: {}\n{}"
        "drivers:\n{}",
        (paths.source / "daemon/profiles" / (o.profile + ".yaml")).string(), plan.bus_uri,
        plan.realtime ? kZeusdRealtimePriority : 0, domain, plan.stop_socket.string(),
        paths.run_dir.string(),
        o.record.empty() ? "" : fmt::format("  path: {}\n", o.record.string()),
        drivers.empty() ? "  []\n" : drivers);
    plan.zeusd = {
        "zeusd", {exe("zeusd"), "--config", config.string()}, Role::kSupervisor, false, kTimedNice};
  } else {
    plan.missing.push_back("zeusd is not built: nothing owns the bus");
  }

  if (o.client == ClientKind::kRoute && built(paths, "zeus-example-route-follower") &&
      built(paths, "zeusd")) {
    // The separate GNSS simulator drives its own circle, whatever the car does, so the route
    // follower dead-reckons from wheel speed and steering (zeus-sim's GNSS follows the car).
    plan.client = {"autonomy",
                   {exe("zeus-example-route-follower"), "--route", route_file.string(),
                    "--localization", "odometry", "--supervisor-socket", plan.stop_socket.string()},
                   Role::kClient,
                   true,
                   kTimedNice};
    plan.client_words =
        fmt::format("zeus-example-route-follower drives {} (pure pursuit, speed PI)",
                    o.scenario.filename().string());
  } else if (o.client == ClientKind::kSine && built(paths, "zeus-example-sine") &&
             built(paths, "zeusd")) {
    plan.client = {"autonomy", {exe("zeus-example-sine")}, Role::kClient, true, kTimedNice};
    plan.client_words =
        "zeus-example-sine arms, engages, steers a 0.2 Hz sine for 20 s, disengages";
  } else if (o.client != ClientKind::kNone) {
    plan.missing.push_back(fmt::format("the {} client or zeusd is not built: no autonomy client",
                                       to_string(o.client)));
  }
  return plan;
}

}  // namespace zeus::bench
