#include "autonomy_drive.hpp"

#include <fmt/format.h>
#include <sys/socket.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "support/bench.hpp"
#include "support/child_process.hpp"
#include "support/ports.hpp"
#include "support/sim_control.hpp"
#include "zeus/testing/dds_domain.hpp"

namespace zeus::itest {

using namespace std::chrono_literals;

std::string missing_drive_binaries() {
  std::string missing;
  for (const char* name : {"zeus-sim", "zeusd", "zeus-autonomy"})
    if (binary(name).empty()) missing += std::string(missing.empty() ? "" : ", ") + name;
  return missing;
}

DriveResult drive(const DriveOptions& o) {
  DriveResult r;
  r.dir = test_dir(o.test_name);
  zeus::testing::DdsDomainLease domain;
  const std::string bus = "vbus:" + unique_bus_name(o.test_name);
  const auto gnss_port = free_loopback_port(SOCK_STREAM);
  const auto lidar_port = free_loopback_port(SOCK_DGRAM);
  const auto position_port = free_loopback_port(SOCK_DGRAM);
  const auto camera_port = free_loopback_port(SOCK_STREAM);
  const auto judge_path = r.dir / "judge.json";
  const auto sim_socket = r.dir / "sim.sock";

  std::vector<std::string> sim_argv = {binary("zeus-sim").string(),
                                       "--scenario",
                                       o.scenario.string(),
                                       "--bus",
                                       bus,
                                       "--clock",
                                       o.real_time ? "realtime" : "lockstep",
                                       "--control",
                                       sim_socket.string(),
                                       "--gnss",
                                       fmt::format("tcp-listen:127.0.0.1:{}", gnss_port),
                                       "--lidar-data",
                                       fmt::format("127.0.0.1:{}", lidar_port),
                                       "--lidar-position",
                                       fmt::format("127.0.0.1:{}", position_port),
                                       "--camera-port",
                                       o.camera ? std::to_string(camera_port) : "none",
                                       "--judge-json",
                                       judge_path.string()};
  // As the integration bench does: the simulated car and zeusd ahead of whatever else loads
  // the machine (SCHED_FIFO where permitted, else nice -10), so a stall is not a fault.
  if (!o.rig.empty()) sim_argv.insert(sim_argv.end(), {"--rig", o.rig.string()});
  sim_argv.insert(sim_argv.end(), o.sim_args.begin(), o.sim_args.end());
  // In real time, as the bench runs them: zeus-sim's car and LIDAR threads at SCHED_FIFO 15
  // where permitted (its camera below them), the autonomy at nice -10; a whole process at
  // SCHED_FIFO would starve the simulator's car thread behind its own renderers and zeusd's
  // driver threads behind the autonomy's perception.
  const std::vector<std::string> nice_prefix{"/usr/bin/nice", "-n", "-10"};
  const auto prefix = o.real_time ? nice_prefix : priority_prefix();
  if (o.real_time && realtime_permitted())
    sim_argv.insert(sim_argv.end(), {"--realtime-priority", "15"});
  sim_argv.insert(sim_argv.begin(), prefix.begin(), prefix.end());
  auto sim = std::make_unique<ChildProcess>(sim_argv, r.dir / "sim.log");
  if (!sim->wait_for_log("ready", 20s))
    throw std::runtime_error("zeus-sim not ready:\n" + sim->log());
  SimControl control(sim_socket, 10s);

  // The stepper: 10 ms of simulated time per 10 ms of wall time, from now until told to stop.
  std::atomic<bool> stepping{true};
  std::atomic<long> steps{0};
  std::string stepper_error;
  const auto sim_start = std::chrono::steady_clock::now();
  // Simulated seconds so far: stepped, or (real time) the wall clock's.
  const auto sim_seconds = [&] {
    return o.real_time
               ? std::chrono::duration<double>(std::chrono::steady_clock::now() - sim_start).count()
               : double(steps.load()) * 0.01;
  };
  std::thread stepper([&] {
    if (o.real_time) return;
    RealtimeThreadScope realtime;
    auto next = std::chrono::steady_clock::now();
    try {
      // Past the drive's end too, while the processes are stopped (a frozen world would be a
      // fault to zeusd).
      while (stepping && double(steps.load()) * 0.01 < o.max_sim_s + 30) {
        next += 10ms;
        std::this_thread::sleep_until(next);
        // Behind (a loaded machine): go on from now rather than catch up in a burst.
        if (std::chrono::steady_clock::now() - next > 100ms)
          next = std::chrono::steady_clock::now();
        control.request({{"cmd", "step"}, {"dt_ms", 10}});
        ++steps;
      }
    } catch (const std::exception& e) {
      stepper_error = e.what();
    }
  });

  const auto config = r.dir / "zeusd.yaml";
  const std::string stop_socket = (r.dir / "zeusd.sock").string();
  std::ofstream(config) << fmt::format(
      "vehicle:\n  profile: {}/daemon/profiles/zeus_dbw.yaml\n"
      "can:\n  bus: \"{}\"\n"
      "link:\n  domain_id: {}\n  stop_socket: \"{}\"\n  unsecured_anyone_may_command: true\n"
      "control:\n  status_period_s: 0.5\n  realtime_priority: {}\n"
      "{}"
      "drivers:\n"
      "  - {{name: gnss, kind: gnss, uri: \"tcp:127.0.0.1:{}\", expected_rate_hz: 10, reaction: "
      "warn}}\n"
      "  - {{name: lidar, kind: lidar, uri: \"udp:127.0.0.1:{}?position={}\", expected_rate_hz: "
      "10, "
      "model: {}{}, reaction: warn}}\n"
      "{}",
      ZEUS_SOURCE_DIR, bus, domain.id(), stop_socket,
      realtime_permitted() ? kZeusdRealtimePriority : 0,
      o.record_bus ? fmt::format("recording:\n  path: \"{}\"\n", (r.dir / "bus.log").string())
                   : std::string(),
      gnss_port, lidar_port, position_port, o.lidar_model,
      o.lidar_calibration.empty()
          ? std::string()
          : fmt::format(", calibration: \"{}\"", o.lidar_calibration.string()),
      o.camera ? fmt::format("  - {{name: front, kind: camera, uri: "
                             "\"mjpeg:http://127.0.0.1:{}/stream.mjpg\", expected_rate_hz: 15, "
                             "raw: false, jpeg: true, reaction: warn}}\n",
                             camera_port)
               : std::string());
  const std::string domain_env = "ZEUS_DDS_DOMAIN=" + std::to_string(domain.id());
  std::vector<std::string> zeusd_argv{binary("zeusd").string(), "--config", config.string()};
  if (!realtime_permitted()) zeusd_argv.insert(zeusd_argv.begin(), {"/usr/bin/nice", "-n", "-10"});
  auto zeusd = std::make_unique<ChildProcess>(zeusd_argv, r.dir / "zeusd.log",
                                              std::vector<std::string>{domain_env});
  const auto started = std::chrono::steady_clock::now();
  std::unique_ptr<ChildProcess> autonomy;
  if (zeusd->wait_for_log("feedback_complete ", 20s)) {
    std::vector<std::string> argv = {binary("zeus-autonomy").string(), "--scenario",
                                     o.scenario.string(), "--supervisor-socket", stop_socket};
    if (!o.camera) argv.insert(argv.end(), {"--camera", "none"});
    if (!o.rig.empty()) argv.insert(argv.end(), {"--rig", o.rig.string()});
    argv.insert(argv.end(), o.autonomy_args.begin(), o.autonomy_args.end());
    // Looking into a drive: ZEUS_DRIVE_SNAPSHOTS=<seconds> has the autonomy write its
    // bird's-eye snapshots that often into the drive's directory.
    if (const char* every = std::getenv("ZEUS_DRIVE_SNAPSHOTS"))
      argv.insert(argv.end(),
                  {"--snapshot", (r.dir / "snapshots").string(), "--snapshot-every", every});
    argv.insert(argv.begin(), prefix.begin(), prefix.end());
    autonomy = std::make_unique<ChildProcess>(argv, r.dir / "autonomy.log",
                                              std::vector<std::string>{domain_env});
    while (stepping && sim_seconds() < o.max_sim_s) {
      if (auto code = autonomy->exit_code(100ms)) {
        r.autonomy_exit = code;
        break;
      }
    }
    std::this_thread::sleep_for(300ms);  // the judge sees the car standing after the end
  }
  r.sim_s = sim_seconds();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  // The world keeps stepping while the autonomy and then zeusd stop.
  if (autonomy) {
    autonomy->signal(SIGINT);
    if (!r.autonomy_exit) autonomy->wait(5s);
    r.autonomy_log = autonomy->log();
  }
  zeusd->signal(SIGINT);
  zeusd->wait(10s);
  r.zeusd_log = zeusd->log();
  stepping = false;
  stepper.join();
  try {
    control.request({{"cmd", "quit"}});
  } catch (const std::exception&) {
    sim->signal(SIGTERM);
  }
  sim->wait(10s);
  r.sim_log = sim->log();
  if (!stepper_error.empty()) r.sim_log += "\nstepper: " + stepper_error;
  // A timing fault, named for the test's output: zeusd itself ran late when it lost the client,
  // or the simulated car's reports lagged (rx_lag: the simulator, stepped in wall time, fell
  // behind its own clock). Whether the machine stalled is measured by the test's main().
  const bool lost = r.zeusd_log.find("liveliness lost") != std::string::npos;
  const bool lagged = r.zeusd_log.find("faults rx_lag") != std::string::npos;
  double late_max_ms = 0;
  for (std::size_t at = r.zeusd_log.find("late_max_us="); at != std::string::npos;
       at = r.zeusd_log.find("late_max_us=", at + 1))
    late_max_ms = std::max(late_max_ms, std::atof(r.zeusd_log.c_str() + at + 12) / 1000);
  if ((lost && late_max_ms >= 50) || lagged)
    r.machine_stall = fmt::format(
        "a timing fault under the drive: zeusd {} (its own steps up to {:.0f} ms late; "
        "files in {})",
        lagged ? "saw the simulated car's reports lag" : "lost the client", late_max_ms,
        r.dir.string());
  std::ifstream in(judge_path);
  std::stringstream text;
  text << in.rdbuf();
  if (!text.str().empty()) r.judge = nlohmann::json::parse(text.str(), nullptr, false);
  const auto table = r.sim_log.find("judge summary");
  if (table != std::string::npos) r.judge_table = r.sim_log.substr(table);
  return r;
}

std::string judge_line(const nlohmann::json& j) {
  if (!j.is_object()) return "no judge result";
  std::string stops;
  for (const auto& s : j.value("stops", nlohmann::json::array()))
    stops += fmt::format(
        "{}node {} {}: {}", stops.empty() ? "" : ", ", s.value("node", 0), s.value("control", ""),
        s.value("stopped", false) ? fmt::format("{:.3f} m", s.value("distance_m", 0.0))
                                  : std::string("not stopped"));
  const auto& max = j["max"];
  const auto& lane = j.contains("lane_offset") ? j["lane_offset"] : nlohmann::json::object();
  return fmt::format(
      "progress {:.3f}{}, lane offset rms {:.3f} m max {:.3f} m, stops [{}], counts {}, max accel "
      "{:.2f} decel {:.2f} jerk {:.2f} lateral {:.2f} speed {:.2f} over-limit {:.2f}",
      j.value("route_progress", 0.0), j.value("route_completed", false) ? " (completed)" : "",
      lane.value("rms_m", -1.0), lane.value("max_m", -1.0), stops, j["counts"].dump(),
      max.value("accel_mps2", 0.0), max.value("decel_mps2", 0.0), max.value("jerk_mps3", 0.0),
      max.value("lateral_mps2", 0.0), max.value("speed_mps", 0.0),
      max.value("over_limit_mps", 0.0));
}

}  // namespace zeus::itest
