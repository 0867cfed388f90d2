// zeus-autonomy: the reference autonomy as a process on zeus_client. It reads the scenario's
// map and route, plans the route (A* on the lanes, smoothed), then each cycle localises from
// zeusd's GNSS stream and the vehicle's speed and steering, perceives and tracks on the LIDAR
// stream, reads the signals ahead from the camera, plans the speed (stop lines, signals,
// pedestrians, posted and curvature limits) and commands the NMPC's acceleration and steering.
// Whenever it cannot go on safely (a stream stopped, the GNSS jumped, no route) it says why and
// commands a stop itself, before zeusd's watchdog must. docs/autonomy.md, "The process".
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <zeus/hal/config_error.hpp>

#include "autonomy.hpp"

namespace {
std::atomic<bool> g_stop{false};
}

int main(int argc, char** argv) {
  zeus::reference::process::Options o;
  CLI::App app{
      "zeus-autonomy: the reference autonomy (perception, tracking, planning, NMPC) "
      "driving a scenario's route through zeusd"};
  app.add_option("--scenario", o.scenario, "scenario YAML: its map and route (docs/sim.md)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--rig", o.rig, "sensor rig YAML (default: the scenario's rig:, else built in)")
      ->check(CLI::ExistingFile);
  app.add_option("--gnss", o.gnss, "GNSS receiver name in zeusd's drivers")->capture_default_str();
  app.add_option("--lidar", o.lidar, "LIDAR name in zeusd's drivers")->capture_default_str();
  app.add_option("--camera", o.camera, "camera name in zeusd's drivers ('none': no camera)")
      ->capture_default_str();
  app.add_option("--supervisor-socket", o.supervisor_socket,
                 "zeusd's local stop socket ('auto': the domain's default)")
      ->capture_default_str();
  app.add_option("--max-speed", o.max_speed_mps, "m/s where no limit is posted")
      ->check(CLI::Range(0.5, 20.0))
      ->capture_default_str();
  app.add_option("--rate", o.rate_hz, "control cycles per second")
      ->check(CLI::Range(10.0, 100.0))
      ->capture_default_str();
  app.add_option("--sensor-timeout", o.sensor_timeout_s,
                 "s without a LIDAR revolution or vehicle state before it stops the car; "
                 "below zeusd's stale time for the LIDAR (2 / its expected_rate_hz), so the "
                 "process stops the car before zeusd's reaction must")
      ->check(CLI::Range(0.1, 5.0))
      ->capture_default_str();
  app.add_option("--latency-log", o.latency_log,
                 "write a line per first command from each LIDAR revolution: the cloud's stamp, "
                 "its arrival and the command's send time (ns), and its sequence number");
  app.add_option("--timeout", o.timeout_s, "give up after this many seconds (0 = never)")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--snapshot", o.snapshot_dir,
                 "write a bird's-eye PNG of the cloud, tracks, path and plan into this "
                 "directory (snapshot-<seconds>.png)");
  app.add_option("--snapshot-every", o.snapshot_every_s, "s between snapshots")
      ->check(CLI::Range(0.05, 60.0))
      ->capture_default_str();
  app.add_option("--gnss-bias", o.gnss_bias_enu_m,
                 "the receiver's bias against the map, E N U metres (subtracted)")
      ->expected(3);
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, [](int) { g_stop = true; });
  std::signal(SIGTERM, [](int) { g_stop = true; });
  try {
    return zeus::reference::process::run(o, g_stop);
  } catch (const zeus::hal::ConfigError& e) {
    std::fprintf(stderr, "zeus-autonomy: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zeus-autonomy: %s\n", e.what());
    return 1;
  }
}
