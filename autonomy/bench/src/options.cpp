#include "zeus/bench/options.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>

namespace zeus::bench {

namespace {

const char* kEnvNames[] = {"ZEUS_BENCH_SCENARIO", "ZEUS_BENCH_SECONDS",   "ZEUS_BENCH_BUS",
                           "ZEUS_DDS_DOMAIN",     "ZEUS_BENCH_PORT_BASE", "ZEUS_BENCH_PROFILE",
                           "ZEUS_BENCH_CLIENT",   "ZEUS_BENCH_RECORD",    "ZEUS_BENCH_CAN",
                           "ZEUS_BENCH_HEADLESS", "ZEUS_BENCH_RIG",       "ZEUS_BENCH_SECURE",
                           "ZEUS_BENCH_LOCKSTEP"};

double parse_seconds(const std::string& where, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(v) || v < 0 || v > 1e6)
    throw UsageError(fmt::format("{}: '{}' is not a number of seconds (0..1000000)", where, text));
  return v;
}

std::uint64_t parse_uint(const std::string& where, const std::string& text, std::uint64_t min,
                         std::uint64_t max) {
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc{} || ptr != text.data() + text.size() || v < min || v > max)
    throw UsageError(
        fmt::format("{}: '{}' is not a whole number in {}..{}", where, text, min, max));
  return v;
}

ClientKind parse_client(const std::string& where, const std::string& text) {
  if (text == "route") return ClientKind::kRoute;
  if (text == "sine") return ClientKind::kSine;
  if (text == "reference") return ClientKind::kReference;
  if (text == "none") return ClientKind::kNone;
  throw UsageError(
      fmt::format("{}: '{}' is not known (route, sine, reference or none)", where, text));
}

bool parse_bool(const std::string& where, const std::string& text) {
  if (text == "1" || text == "true" || text == "yes") return true;
  if (text == "0" || text == "false" || text == "no" || text.empty()) return false;
  throw UsageError(fmt::format("{}: '{}' is not 0 or 1", where, text));
}

// Applies one setting, from a flag ("--duration") or its variable ("ZEUS_BENCH_SECONDS=").
void apply(BenchOptions& o, const std::string& name, const std::string& where,
           const std::string& value) {
  if (name == "--scenario") {
    if (value.empty()) throw UsageError(where + ": needs a file");
    std::error_code ec;
    if (!std::filesystem::is_regular_file(value, ec))
      throw UsageError(fmt::format("{}: '{}' is not a file", where, value));
    o.scenario = std::filesystem::absolute(value);
  } else if (name == "--rig") {
    if (value.empty()) throw UsageError(where + ": needs a file");
    std::error_code ec;
    if (!std::filesystem::is_regular_file(value, ec))
      throw UsageError(fmt::format("{}: '{}' is not a file", where, value));
    o.rig = std::filesystem::absolute(value);
  } else if (name == "--secure") {
    o.secure = parse_bool(where, value);
  } else if (name == "--lockstep") {
    o.lockstep = parse_bool(where, value);
  } else if (name == "--duration") {
    o.duration_s = parse_seconds(where, value);
  } else if (name == "--can") {
    if (value.empty() || value.size() > 15 || value.find_first_of("/ :") != std::string::npos)
      throw UsageError(
          fmt::format("{}: '{}' is not a network interface name (e.g. vcan0)", where, value));
    o.can = value;
  } else if (name == "--bus") {
    if (value.empty() || value.find_first_of("/ ") != std::string::npos)
      throw UsageError(fmt::format("{}: '{}' is not a vbus name", where, value));
    o.bus = value;
  } else if (name == "--domain") {
    o.domain = static_cast<std::uint32_t>(parse_uint(where, value, 0, 232));
  } else if (name == "--port-base") {
    o.port_base = static_cast<std::uint16_t>(parse_uint(where, value, 1024, 65532));
  } else if (name == "--profile") {
    if (value.empty() || value.find('/') != std::string::npos)
      throw UsageError(
          fmt::format("{}: '{}' is not a profile name (daemon/profiles/NAME.yaml)", where, value));
    o.profile = value;
  } else if (name == "--client") {
    o.client = parse_client(where, value);
  } else if (name == "--record") {
    if (value.empty()) throw UsageError(where + ": needs a file");
    o.record = std::filesystem::absolute(value);
  } else if (name == "--headless") {
    o.headless = parse_bool(where, value);
  }
}

}  // namespace

const std::vector<FlagSpec>& flag_table() {
  static const std::vector<FlagSpec> table = {
      {"--scenario", true, "ZEUS_BENCH_SCENARIO",
       "zeus-sim scenario (docs/sim.md); default hal/sim/world/data/scenarios/default.yaml"},
      {"--rig", true, "ZEUS_BENCH_RIG",
       "zeus-sim sensor rig (LIDAR model, camera); default: the scenario's rig"},
      {"--headless", false, "ZEUS_BENCH_HEADLESS",
       "a status line per second instead of the live view"},
      {"--duration", true, "ZEUS_BENCH_SECONDS",
       "stop by itself after S seconds (0 = on a signal)"},
      {"--can", true, "ZEUS_BENCH_CAN", "a kernel CAN interface (vcan0) instead of a fresh vbus"},
      {"--bus", true, "ZEUS_BENCH_BUS", "vbus name (default bench-<pid>)"},
      {"--domain", true, "ZEUS_DDS_DOMAIN", "DDS domain 0..232 (default: a free one, 0 first)"},
      {"--port-base", true, "ZEUS_BENCH_PORT_BASE",
       "sensor ports base..base+3 (default: free ones)"},
      {"--profile", true, "ZEUS_BENCH_PROFILE", "vehicle profile in daemon/profiles (zeus_dbw)"},
      {"--client", true, "ZEUS_BENCH_CLIENT", "route (the default), sine, reference or none"},
      {"--record", true, "ZEUS_BENCH_RECORD", "zeusd records the bus into this file from start-up"},
      {"--secure", false, "ZEUS_BENCH_SECURE",
       "DDS Security: a throw-away key set; zeusd and the client each with an identity"},
      {"--lockstep", false, "ZEUS_BENCH_LOCKSTEP",
       "zeus-sim in lockstep, stepped at the wall clock's pace: the summary gives its real-time "
       "factor"},
      {"--check-args", false, "", "only check the arguments, then exit"},
      {"--list-flags", false, "", "print the flags, one a line, then exit"},
      {"--help", false, "", "this text"},
  };
  return table;
}

std::string usage_text() {
  std::string text =
      "usage: zeus-bench [FLAGS]  (./zeus bench [FLAGS]): the bus, the simulated car and sensors,\n"
      "zeusd, an autonomy client and a live status view; Ctrl-C (or --duration) ends it.\n";
  for (const auto& f : flag_table()) {
    std::string name = f.name + (f.takes_value ? " VALUE" : "");
    text += fmt::format("  {:<20} {}{}\n", name, f.help, f.env.empty() ? "" : " [" + f.env + "]");
  }
  return text;
}

std::map<std::string, std::string> bench_environment() {
  std::map<std::string, std::string> env;
  for (const char* name : kEnvNames) {
    if (const char* v = std::getenv(name)) env[name] = v;
  }
  return env;
}

BenchOptions parse_options(const std::vector<std::string>& args,
                           const std::map<std::string, std::string>& env) {
  BenchOptions o;
  for (const auto& f : flag_table()) {
    if (f.env.empty()) continue;
    const auto it = env.find(f.env);
    if (it == env.end()) continue;
    if (f.env == "ZEUS_DDS_DOMAIN" && it->second.empty()) continue;
    apply(o, f.name, f.env, it->second);
  }
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string arg = args[i];
    std::optional<std::string> inline_value;
    if (const auto eq = arg.find('='); arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      inline_value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
    }
    const FlagSpec* spec = nullptr;
    for (const auto& f : flag_table()) {
      if (f.name == arg) spec = &f;
    }
    if (spec == nullptr)
      throw UsageError(
          fmt::format("unknown argument '{}' (zeus-bench --help lists the flags)", args[i]));
    if (!spec->takes_value) {
      if (inline_value) throw UsageError(fmt::format("{} takes no value", arg));
      if (arg == "--check-args")
        o.check_args = true;
      else if (arg == "--list-flags")
        o.list_flags = true;
      else if (arg == "--help")
        o.help = true;
      else
        apply(o, arg, arg, "1");
      continue;
    }
    std::string value;
    if (inline_value) {
      value = *inline_value;
    } else {
      if (i + 1 >= args.size()) throw UsageError(fmt::format("{} needs a value", arg));
      value = args[++i];
    }
    apply(o, arg, arg, value);
  }
  return o;
}

const char* to_string(ClientKind kind) {
  switch (kind) {
    case ClientKind::kRoute:
      return "route";
    case ClientKind::kSine:
      return "sine";
    case ClientKind::kReference:
      return "reference";
    case ClientKind::kNone:
      return "none";
  }
  return "?";
}

}  // namespace zeus::bench
