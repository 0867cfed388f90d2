// The process's loop (main.cpp parses the command line).
#pragma once

#include <atomic>
#include <string>
#include <vector>

namespace zeus::reference::process {

struct Options {
  std::string scenario, rig;
  std::string gnss = "gnss", lidar = "lidar", camera = "front";
  std::string supervisor_socket = "auto";
  std::string latency_log;  // "" = none
  double max_speed_mps = 8.0;
  double rate_hz = 50.0;
  double sensor_timeout_s = 0.15;  // under zeusd's 2 periods of a 10 Hz LIDAR
  double timeout_s = 0;
  std::string snapshot_dir;  // "": no snapshots
  double snapshot_every_s = 0.5;
  std::vector<double> gnss_bias_enu_m{0, 0, 0};
};

// 0: route completed; 1: stopped early (it says why); throws hal::ConfigError on bad input.
int run(const Options& options, const std::atomic<bool>& stop);

}  // namespace zeus::reference::process
