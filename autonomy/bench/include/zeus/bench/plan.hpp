// What a bench runs: the processes and zeusd's configuration, from the options, the scenario
// and what is built. The simulated world is one zeus-sim (the car on the bus and its GNSS,
// LIDAR and camera rendered from that one world); each sensor port is one the kernel had free,
// so two benches never meet. The autonomy client is picked by its kind in client_spec().
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "zeus/bench/options.hpp"
#include "zeus/bench/scenario.hpp"
#include "zeus/bench/supervisor.hpp"

namespace zeus::bench {

struct Paths {
  std::filesystem::path bin;      // the built executables
  std::filesystem::path source;   // the source tree (profiles, default scenario)
  std::filesystem::path run_dir;  // this session's logs and outputs
};

// The identity directories of a --secure bench (made by make_bench_keys).
struct BenchKeys {
  std::filesystem::path zeusd, client, observer;
};

struct Plan {
  std::string bus_uri;  // vbus:NAME or socketcan:IF
  std::uint32_t domain = 0;
  std::vector<ChildSpec> devices;     // started first
  ChildSpec zeusd;                    // empty argv when zeusd is not built
  std::string zeusd_config;           // its YAML
  ChildSpec client;                   // empty argv when none
  std::filesystem::path truth;        // the simulated car's ground truth (JSON lines)
  std::filesystem::path sim_control;  // zeus-sim's control socket ("" when not run)
  std::filesystem::path judge_json;   // zeus-sim's final judge verdict
  std::filesystem::path stop_socket;  // zeusd's local stop socket
  std::vector<std::string> missing;   // what is not built, in words
  std::string client_words;           // what the client does, for the user
  bool realtime = false;              // zeusd's control and DDS receive threads at SCHED_FIFO
  int sim_realtime_priority = 0;      // zeus-sim's (and a lockstep stepper's) when realtime
  std::optional<BenchKeys> keys;      // secured link
};

// `route_file`: what the route-following client drives (the scenario's route, written out);
// `keys`: the identities of a secured bench (nullopt: unsecured).
Plan make_plan(const BenchOptions& options, const Paths& paths, std::uint32_t domain,
               const std::string& bus_name, const BenchScenario& scenario,
               const std::filesystem::path& route_file,
               const std::optional<BenchKeys>& keys = std::nullopt);

// A throw-away key set in `dir` (`zeusctl keys init`, then an identity each for zeusd, the
// client and the bench's own view; docs/security.md). Throws hal::ConfigError naming the
// step that failed with zeusctl's output.
BenchKeys make_bench_keys(const Paths& paths, const std::filesystem::path& dir);

// The SocketCAN interface's state ("" when usable), e.g. "no such interface vcan0 (...)".
std::string can_interface_problem(const std::string& interface);

}  // namespace zeus::bench
