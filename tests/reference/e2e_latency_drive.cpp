// e2e_latency_drive OUT_DIR SECONDS [--lockstep]: the drive the end-to-end latency harness
// (tests/bench/harness_e2e_latency.sh) measures. zeus-sim with the HDL-64E S2 rig (10 Hz) and
// its camera streaming, zeusd with the GNSS, LIDAR and camera drivers recording the bus, and
// zeus-autonomy driving the five-waypoint route, each a real process (autonomy_drive.hpp). By
// default zeus-sim keeps its own real-time clock (what the figure must be measured on);
// --lockstep steps it from here, 10 ms per 10 ms of wall time, in bursts. Writes into OUT_DIR:
//   revolutions.log  zeus-sim: each LIDAR packet completing a revolution (UTC stamp, sent at)
//   commands.log     zeus-autonomy: the first command of each revolution (--latency-log)
//   bus.log          zeusd's candump -L recording (its own frames marked T)
//   drive.json       the clock, the judge's verdict, the machine-stall note, the exits
// and the three processes' logs. Exit 0 when the logs are there, 1 otherwise, 2 on bad usage.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "autonomy_drive.hpp"

namespace {

int usage(const std::string& why) {
  std::cerr << "e2e_latency_drive: " << why << "\nusage: e2e_latency_drive OUT_DIR SECONDS "
            << "[--lockstep]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) return usage("expected 2 or 3 arguments");
  const std::filesystem::path out = argv[1];
  char* end = nullptr;
  const double seconds = std::strtod(argv[2], &end);
  if (end == argv[2] || *end != '\0' || !(seconds >= 5 && seconds <= 3600))
    return usage(std::string("SECONDS must be a number in [5, 3600], got '") + argv[2] + "'");
  bool lockstep = false;
  if (argc == 4) {
    if (std::string(argv[3]) != "--lockstep")
      return usage(std::string("unknown argument '") + argv[3] + "'");
    lockstep = true;
  }
  if (const auto missing = zeus::itest::missing_drive_binaries(); !missing.empty())
    return usage("not built: " + missing);
  const std::filesystem::path source = ZEUS_SOURCE_DIR;
  const std::filesystem::path calibration =
      std::filesystem::path(ZEUS_SHARED_DATA) / "velodyne/calibration/64e_s2.1-sztaki.xml";
  if (!std::filesystem::is_regular_file(calibration))
    return usage("needs the shared corpus's HDL-64E calibration " + calibration.string());
  std::filesystem::create_directories(out);
  const auto dir = std::filesystem::absolute(out);

  zeus::itest::DriveOptions o;
  o.scenario = source / "tests/reference/scenarios/five_waypoints.yaml";
  o.test_name = "e2e-latency";
  o.max_sim_s = seconds;
  o.camera = true;
  o.real_time = !lockstep;
  o.rig = source / "hal/sim/world/data/rigs/hdl64e_s2.yaml";
  o.lidar_model = "hdl64e_s2";
  o.lidar_calibration = calibration;
  o.record_bus = true;
  o.sim_args = {"--revolution-log", (dir / "revolutions.log").string()};
  o.autonomy_args = {"--latency-log", (dir / "commands.log").string()};
  const auto r = zeus::itest::drive(o);

  for (const char* name : {"bus.log", "sim.log", "zeusd.log", "autonomy.log", "zeusd.yaml"}) {
    std::error_code ec;
    std::filesystem::copy_file(r.dir / name, dir / name,
                               std::filesystem::copy_options::overwrite_existing, ec);
  }
  nlohmann::json summary = {{"clock", lockstep ? "lockstep" : "real time"},
                            {"seconds", r.sim_s},
                            {"wall_s", r.wall_s},
                            {"judge", r.judge},
                            {"judge_line", zeus::itest::judge_line(r.judge)},
                            {"machine_stall", r.machine_stall},
                            {"autonomy_exit", r.autonomy_exit ? *r.autonomy_exit : -1}};
  std::ofstream(dir / "drive.json") << summary.dump(2) << "\n";
  std::cout << "e2e_latency_drive: " << (lockstep ? "lockstep" : "real time") << ", " << r.sim_s
            << " s; " << zeus::itest::judge_line(r.judge) << "\n";
  if (!r.machine_stall.empty()) std::cout << "e2e_latency_drive: " << r.machine_stall << "\n";
  for (const char* name : {"revolutions.log", "commands.log", "bus.log"})
    if (!std::filesystem::is_regular_file(dir / name)) {
      std::cerr << "e2e_latency_drive: no " << name << " (logs in " << r.dir.string() << ")\n";
      return 1;
    }
  return 0;
}
