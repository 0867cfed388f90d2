// What `./zeus bench` is asked to do: its flags, and the ZEUS_BENCH_* environment variables
// they override. Every flag is in flag_table() so the zeus script can refuse an unknown one
// before anything is installed or built (and a test keeps the two lists equal).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "zeus/hal/config_error.hpp"

namespace zeus::bench {

// A bad flag, value or environment variable; what() names it. Exit status 2.
class UsageError : public hal::ConfigError {
 public:
  using hal::ConfigError::ConfigError;
};

enum class ClientKind { kRoute, kSine, kReference, kNone };

struct BenchOptions {
  std::filesystem::path scenario;          // zeus-sim's scenario; default: the shipped default.yaml
  std::filesystem::path rig;               // zeus-sim's sensor rig; "" = the scenario's
  bool headless = false;                   // a line per second instead of the live view
  double duration_s = 0;                   // stop by itself after this long; 0 = until a signal
  std::string can;                         // "" = a fresh vbus; else a SocketCAN interface (vcan0)
  std::string bus;                         // vbus name; "" = bench-<pid>
  std::optional<std::uint32_t> domain;     // DDS domain; nullopt = pick a free one
  std::optional<std::uint16_t> port_base;  // sensor ports base..base+3; nullopt = free ones
  std::string profile = "zeus_dbw";
  ClientKind client = ClientKind::kRoute;
  std::filesystem::path record;  // zeusd records the bus into this file from start-up
  bool secure = false;           // DDS Security with a key set made for this run
  bool lockstep = false;         // zeus-sim stepped by the bench (its real-time factor measured)
  bool check_args = false;       // only validate, then exit 0
  bool list_flags = false;       // print flag_table() and exit
  bool help = false;
};

struct FlagSpec {
  std::string name;  // "--duration"
  bool takes_value;
  std::string env;  // the ZEUS_BENCH_* (or other) variable it overrides, "" = none
  std::string help;
};
const std::vector<FlagSpec>& flag_table();

// Parses argv[1..] over the environment `env` (name -> value). Throws UsageError.
BenchOptions parse_options(const std::vector<std::string>& args,
                           const std::map<std::string, std::string>& env);
// The process's environment as parse_options takes it (only the variables it reads).
std::map<std::string, std::string> bench_environment();
std::string usage_text();

const char* to_string(ClientKind kind);

}  // namespace zeus::bench
