// What a bench runs: the processes and zeusd's configuration, from the options and what is
// built. Today the simulated world is the separate device simulators (hal/sim/{vehicle,gnss,
// lidar,camera}); each sensor port is one the kernel had free, so two benches never meet.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "zeus/bench/options.hpp"
#include "zeus/bench/supervisor.hpp"

namespace zeus::bench {

struct Paths {
  std::filesystem::path bin;      // the built executables
  std::filesystem::path source;   // the source tree (profiles, default route)
  std::filesystem::path run_dir;  // this session's logs and outputs
};

struct Plan {
  std::string bus_uri;  // vbus:NAME or socketcan:IF
  std::uint32_t domain = 0;
  std::vector<ChildSpec> devices;     // started first
  ChildSpec zeusd;                    // empty argv when zeusd is not built
  std::string zeusd_config;           // its YAML
  ChildSpec client;                   // empty argv when none
  std::filesystem::path truth;        // the simulated car's ground truth (JSON lines)
  std::filesystem::path stop_socket;  // zeusd's local stop socket
  std::vector<std::string> missing;   // what is not built, in words
  std::string client_words;           // what the client does, for the user
  bool realtime = false;              // zeusd's control and DDS receive threads at SCHED_FIFO
};

// `route_file`: what the route-following client drives.
Plan make_plan(const BenchOptions& options, const Paths& paths, std::uint32_t domain,
               const std::string& bus_name, const std::filesystem::path& route_file);

// The SocketCAN interface's state ("" when usable), e.g. "no such interface vcan0 (...)".
std::string can_interface_problem(const std::string& interface);

}  // namespace zeus::bench
