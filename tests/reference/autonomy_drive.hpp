// One closed-loop drive for the end-to-end tests: zeus-sim in lockstep (its control socket),
// zeusd with the simulator's GNSS, LIDAR and camera as drivers, and zeus-autonomy, each a real
// process on a fresh vbus and DDS domain. The test thread steps the simulator 10 ms at a time
// at the wall clock's pace (zeusd and the autonomy keep wall time), so the judge sees the same
// drive as long as their timing repeats. Every process is stopped at the end.
#pragma once

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace zeus::itest {

struct DriveOptions {
  std::filesystem::path scenario;  // the shipped scenario, or one the test wrote
  std::string test_name;
  double max_sim_s = 90;  // the drive ends here if the autonomy has not exited
  // The camera only where a signal must be read: rendering it is most of the simulator's work.
  bool camera = false;
  // zeus-sim on its own clock (real time) instead of stepped by the test thread: max_sim_s is
  // then wall time.
  bool real_time = false;
  std::filesystem::path rig;  // zeus-sim's and the autonomy's --rig (empty: the scenario's)
  std::string lidar_model = "vlp16";
  std::filesystem::path lidar_calibration;           // zeusd's driver (empty: the model's built-in)
  bool record_bus = false;                           // zeusd's candump recording into dir/bus.log
  std::vector<std::string> sim_args, autonomy_args;  // appended to each command line
};

struct DriveResult {
  nlohmann::json judge;  // the judge's JSON (docs/sim.md)
  std::string judge_table;
  std::string autonomy_log, zeusd_log, sim_log;
  std::optional<int> autonomy_exit;  // nullopt: still running when the drive ended
  double sim_s = 0;                  // simulated time stepped
  double wall_s = 0;
  std::filesystem::path dir;
  // A timing fault under the drive (zeusd lost the client while its own steps ran late, or saw
  // the car's reports lag), with the figures; empty when there was none. Only a hint for the
  // reader: the test binary's main() measures whether the machine itself stalled.
  std::string machine_stall;
};

// Empty when zeus-sim, zeusd and zeus-autonomy are built; else what is missing.
std::string missing_drive_binaries();
DriveResult drive(const DriveOptions& options);
// "lane offset rms 0.041 m, max 0.120 m, stops [node 5: 0.16 m], ..." for the test's output.
std::string judge_line(const nlohmann::json& judge);

}  // namespace zeus::itest
