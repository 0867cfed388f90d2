#include "zeus/vehicle/profile.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "zeus/dbc/integrity.hpp"
#include "zeus/dbc/parser.hpp"
#include "zeus/safety/core.hpp"

#ifndef ZEUS_PROFILE_DIR
#define ZEUS_PROFILE_DIR "daemon/profiles"
#endif

namespace zeus::vehicle {
namespace {

// Thrown inside the loader only; load_profile turns it into a Result error.
struct LoadError {
  std::string message;
};

class Loader {
 public:
  explicit Loader(std::filesystem::path path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& problem) const {
    const auto mark = node.Mark();
    if (mark.is_null()) throw LoadError{fmt::format("{}: {}: {}", path_.string(), key, problem)};
    throw LoadError{fmt::format("{}:{}:{}: {}: {}", path_.string(), mark.line + 1, mark.column + 1,
                                key, problem)};
  }

  static std::string text(const YAML::Node& node) {
    if (node.IsScalar()) return node.Scalar();
    YAML::Emitter out;
    out << YAML::Flow << node;
    return out.c_str();
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, fmt::format("expected a number, found {}", text(node)));
    try {
      const double v = node.as<double>();
      if (!std::isfinite(v)) fail(node, key, fmt::format("not a finite number ({})", text(node)));
      return v;
    } catch (const YAML::Exception&) {
      fail(node, key, fmt::format("expected a number, found '{}'", node.Scalar()));
    }
  }

  std::int64_t integer(const YAML::Node& node, const std::string& key) const {
    const double v = number(node, key);
    if (v != std::floor(v) || std::abs(v) > 9.0e15) {
      fail(node, key, fmt::format("expected an integer, found {}", text(node)));
    }
    return static_cast<std::int64_t>(v);
  }

  bool boolean(const YAML::Node& node, const std::string& key) const {
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(node, key, fmt::format("expected true or false, found '{}'", text(node)));
    }
  }

  std::string string(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar() || node.Scalar().empty()) {
      fail(node, key, fmt::format("expected a non-empty string, found '{}'", text(node)));
    }
    return node.Scalar();
  }

  void require_map(const YAML::Node& node, const std::string& key) const {
    if (!node.IsMap()) fail(node, key, fmt::format("expected a mapping, found '{}'", text(node)));
  }

  // Unknown keys are errors: a typo must never fall back to a default on a car.
  void only_keys(const YAML::Node& node, const std::string& key,
                 std::initializer_list<std::string_view> allowed) const {
    for (const auto& kv : node) {
      const auto name = kv.first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        std::string list;
        for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(kv.first, key.empty() ? name : key + "." + name,
             fmt::format("unknown key (allowed: {})", list));
      }
    }
  }

  Profile load(const LoadOptions& options);

 private:
  void load_limits(const YAML::Node& node, safety::Limits& limits) const;
  MessageSpec load_message(const YAML::Node& key_node, const YAML::Node& node, bool command,
                           dbc::Database& db, const std::string& section) const;
  FieldSpec load_field(const YAML::Node& key_node, const YAML::Node& node, bool command,
                       const dbc::Message& message, const std::string& key) const;
  void load_hooks(const YAML::Node& node, safety::Limits& limits) const;
  void bind_torque_frame(const YAML::Node& root, Profile& profile) const;

  std::filesystem::path path_;
};

int gear_value(std::string_view name) {
  static constexpr std::string_view kNames[] = {"none", "park", "reverse", "neutral", "drive"};
  for (int i = 0; i < 5; ++i) {
    if (kNames[i] == name) return i;
  }
  return -1;
}

int brake_state_value(std::string_view name) {
  static constexpr std::string_view kNames[] = {"released", "braking", "holding"};
  for (int i = 0; i < 3; ++i) {
    if (kNames[i] == name) return i;
  }
  return -1;
}

FieldSpec Loader::load_field(const YAML::Node& key_node, const YAML::Node& node, bool command,
                             const dbc::Message& message, const std::string& key) const {
  FieldSpec spec;
  spec.signal = key_node.Scalar();
  const auto index = message.signal_index(spec.signal);
  if (!index) {
    fail(key_node, key, fmt::format("message {} has no signal '{}'", message.name, spec.signal));
  }
  spec.signal_index = *index;

  // yaml-cpp's operator= assigns content, so rebind with reset(), and only to nodes that exist.
  YAML::Node quantity_node;
  bool has_quantity = false;
  if (node.IsScalar()) {
    quantity_node.reset(node);
    has_quantity = true;
  } else {
    require_map(node, key);
    only_keys(
        node, key,
        {"from", "to", "value", "scale", "table", "map", "threshold", "invert", "raw", "fault"});
    if (node["value"]) {
      if (!command) fail(node["value"], key + ".value", "constants are for command fields only");
      spec.constant = number(node["value"], key + ".value");
    }
    if (const auto q = node[command ? "from" : "to"]) {
      quantity_node.reset(q);
      has_quantity = true;
    }
    if (command && node["to"]) fail(node["to"], key + ".to", "command fields use 'from'");
    if (!command && node["from"]) fail(node["from"], key + ".from", "report fields use 'to'");
  }
  bool is_gear = false;
  bool is_brake_state = false;
  if (!spec.constant) {
    if (!has_quantity) fail(node, key, command ? "needs 'from' or 'value'" : "needs 'to'");
    const auto name = string(quantity_node, key);
    if (command) {
      const auto q = parse_command_quantity(name);
      if (!q) fail(quantity_node, key, fmt::format("unknown command quantity '{}'", name));
      spec.quantity = static_cast<int>(*q);
      is_gear = *q == CommandQuantity::kGear;
      is_brake_state = *q == CommandQuantity::kBrakeState;
    } else {
      const auto q = parse_report_quantity(name);
      if (!q) fail(quantity_node, key, fmt::format("unknown report quantity '{}'", name));
      spec.quantity = static_cast<int>(*q);
      is_gear = *q == ReportQuantity::kGear;
    }
  }
  if (node.IsMap()) {
    if (node["raw"]) spec.raw = boolean(node["raw"], key + ".raw");
    if (node["invert"]) spec.invert = boolean(node["invert"], key + ".invert");
    if (node["scale"]) {
      spec.scale = number(node["scale"], key + ".scale");
      if (spec.scale == 0.0) fail(node["scale"], key + ".scale", "must not be 0");
    }
    if (node["threshold"]) spec.threshold = number(node["threshold"], key + ".threshold");
    if (node["fault"]) {
      const auto name = string(node["fault"], key + ".fault");
      const auto kind = parse_fault_kind(name);
      if (!kind) fail(node["fault"], key + ".fault", fmt::format("unknown fault kind '{}'", name));
      spec.fault = *kind;
    }
    if (const auto table = node["table"]) {
      if (!table.IsSequence() || table.size() < 2) {
        fail(table, key + ".table", "expected a list of at least two [quantity, value] pairs");
      }
      for (const auto& point : table) {
        if (!point.IsSequence() || point.size() != 2) {
          fail(point, key + ".table",
               fmt::format("expected [quantity, value], found {}", text(point)));
        }
        spec.table.emplace_back(number(point[0], key + ".table"), number(point[1], key + ".table"));
      }
      for (std::size_t i = 1; i < spec.table.size(); ++i) {
        const bool q_up = spec.table[i].first > spec.table[i - 1].first;
        const double dv = spec.table[i].second - spec.table[i - 1].second;
        const double dv0 = spec.table[1].second - spec.table[0].second;
        if (!q_up || dv == 0.0 || (dv > 0.0) != (dv0 > 0.0)) {
          fail(table[i], key + ".table",
               "quantities must increase and values be strictly monotonic (the table is "
               "inverted when decoding)");
        }
      }
      for (const auto& [q, v] : spec.table) spec.inverse_table.emplace_back(v, q);
      std::sort(spec.inverse_table.begin(), spec.inverse_table.end());
    }
    if (const auto map = node["map"]) {
      require_map(map, key + ".map");
      for (const auto& kv : map) {
        const auto name = kv.first.Scalar();
        int q = 0;
        if (is_gear) {
          q = gear_value(name);
          if (q < 0) fail(kv.first, key + ".map", fmt::format("unknown gear '{}'", name));
        } else if (is_brake_state) {
          q = brake_state_value(name);
          if (q < 0) fail(kv.first, key + ".map", fmt::format("unknown brake state '{}'", name));
        } else {
          q = static_cast<int>(integer(kv.first, key + ".map"));
        }
        if (kv.second.IsSequence()) {
          if (command) fail(kv.second, key + ".map", "a command maps to one value");
          for (const auto& v : kv.second) spec.map.emplace_back(q, integer(v, key + ".map"));
        } else {
          spec.map.emplace_back(q, integer(kv.second, key + ".map." + name));
        }
      }
      if (spec.map.empty()) fail(map, key + ".map", "must not be empty");
      // A map always talks raw values: DBC enumerations are raw integers.
      spec.raw = true;
    }
  }
  if ((is_gear || is_brake_state) && spec.map.empty()) {
    fail(node, key, "gear and brake_state need a 'map' from names to signal values");
  }
  return spec;
}

MessageSpec Loader::load_message(const YAML::Node& key_node, const YAML::Node& node, bool command,
                                 dbc::Database& db, const std::string& section) const {
  MessageSpec spec;
  spec.name = key_node.Scalar();
  const std::string key = section + "." + spec.name;
  const auto* message = db.find_message(spec.name);
  if (!message) fail(key_node, key, fmt::format("no message '{}' in the DBC", spec.name));
  spec.message = message;
  require_map(node, key);
  only_keys(node, key, {"counter", "checksum", "cycle_ms", "min_interval_ms", "fields"});

  dbc::IntegritySpec integrity;
  if (const auto counter = node["counter"]) {
    integrity.counter_signal = string(counter, key + ".counter");
    if (!message->find_signal(integrity.counter_signal)) {
      fail(counter, key + ".counter",
           fmt::format("message {} has no signal '{}'", spec.name, integrity.counter_signal));
    }
  }
  if (const auto checksum = node["checksum"]) {
    require_map(checksum, key + ".checksum");
    only_keys(checksum, key + ".checksum", {"signal", "scheme"});
    if (!checksum["signal"] || !checksum["scheme"]) {
      fail(checksum, key + ".checksum", "needs both 'signal' and 'scheme'");
    }
    integrity.checksum_signal = string(checksum["signal"], key + ".checksum.signal");
    integrity.checksum_scheme = string(checksum["scheme"], key + ".checksum.scheme");
    if (!dbc::ChecksumRegistry::instance().find(integrity.checksum_scheme)) {
      std::string known;
      for (const auto& n : dbc::ChecksumRegistry::instance().names()) {
        known += (known.empty() ? "" : ", ") + n;
      }
      fail(checksum["scheme"], key + ".checksum.scheme",
           fmt::format("unknown scheme '{}' (known: {})", integrity.checksum_scheme, known));
    }
  }
  if (!integrity.counter_signal.empty() || !integrity.checksum_signal.empty()) {
    const auto bound = db.configure_integrity(spec.name, integrity);
    if (!bound) fail(node, key, bound.error_message());
  }
  spec.counter_signal = integrity.counter_signal;
  spec.checksum_signal = integrity.checksum_signal;
  spec.checksum_scheme = integrity.checksum_scheme;

  if (const auto cycle = node["cycle_ms"]) {
    const auto ms = integer(cycle, key + ".cycle_ms");
    if (ms <= 0 || ms > 10000) {
      fail(cycle, key + ".cycle_ms", fmt::format("must be in 1..10000 ms, found {}", ms));
    }
    spec.cycle_ns = ms * 1'000'000;
  } else if (message->cycle_time_ms && *message->cycle_time_ms > 0) {
    spec.cycle_ns = static_cast<std::int64_t>(*message->cycle_time_ms) * 1'000'000;
  } else {
    fail(node, key, "the DBC gives no GenMsgCycleTime for this message: set cycle_ms");
  }
  // The allowed transmit rate the core enforces. Half the cycle by default: zeusd never steps
  // sooner than half a control period after the previous step, so a message sent every n-th
  // step leaves at least n half periods apart.
  spec.min_interval_ns = spec.cycle_ns / 2;
  if (const auto interval = node["min_interval_ms"]) {
    if (!command) fail(interval, key + ".min_interval_ms", "only command messages are sent");
    const double ms = number(interval, key + ".min_interval_ms");
    if (!(ms > 0.0) || ms * 1e6 > static_cast<double>(spec.cycle_ns)) {
      fail(interval, key + ".min_interval_ms",
           fmt::format("must be > 0 and at most the cycle ({} ms), found {}",
                       static_cast<double>(spec.cycle_ns) / 1e6, ms));
    }
    spec.min_interval_ns = std::llround(ms * 1e6);
  }

  const auto fields = node["fields"];
  if (!fields) fail(node, key, "needs 'fields'");
  require_map(fields, key + ".fields");
  if (command && fields.size() > safety::kMaxTxValues) {
    fail(fields, key + ".fields",
         fmt::format("at most {} fields (what the TX decode check reads back), found {}",
                     safety::kMaxTxValues, fields.size()));
  }
  for (const auto& kv : fields) {
    spec.fields.push_back(
        load_field(kv.first, kv.second, command, *message, key + ".fields." + kv.first.Scalar()));
    const auto& name = spec.fields.back().signal;
    if (name == spec.counter_signal || name == spec.checksum_signal) {
      fail(kv.first, key + ".fields." + name, "is the counter/checksum signal; do not map it");
    }
  }
  return spec;
}

void Loader::load_limits(const YAML::Node& node, safety::Limits& l) const {
  require_map(node, "limits");
  only_keys(node, "limits",
            {"wheelbase_m",
             "steer_ratio",
             "steer_angle_max_rad",
             "steer_rate_table",
             "lat_accel_max_mps2",
             "lat_jerk_max_mps3",
             "accel_max_mps2",
             "accel_min_mps2",
             "jerk_up_max_mps3",
             "jerk_down_max_mps3",
             "speed_max_mps",
             "overspeed_decel_mps2",
             "brake_decel_max_mps2",
             "brake_rate_max_mps3",
             "standstill_speed_mps",
             "brake_hold_decel_mps2",
             "safe_stop_decel_mps2",
             "safe_stop_jerk_mps3",
             "park_after_standstill_s",
             "command_timeout_ms",
             "feedback_lag_periods",
             "override_steer_torque_nm",
             "override_brake_pedal",
             "override_accel_pedal",
             "slow_speed_mps",
             "ecu_enable_grace_ms",
             "plausible_decel_mps2",
             "speed_mismatch_mps",
             "speed_mismatch_fraction",
             "speed_mismatch_debounce_ms"});
  const auto get = [&](const char* name, double& out) {
    if (node[name]) out = number(node[name], std::string("limits.") + name);
  };
  get("wheelbase_m", l.wheelbase_m);
  get("steer_ratio", l.steer_ratio);
  get("steer_angle_max_rad", l.steer_angle_max_rad);
  get("lat_accel_max_mps2", l.lat_accel_max_mps2);
  get("lat_jerk_max_mps3", l.lat_jerk_max_mps3);
  get("accel_max_mps2", l.accel_max_mps2);
  get("accel_min_mps2", l.accel_min_mps2);
  get("jerk_up_max_mps3", l.jerk_up_max_mps3);
  get("jerk_down_max_mps3", l.jerk_down_max_mps3);
  get("speed_max_mps", l.speed_max_mps);
  get("overspeed_decel_mps2", l.overspeed_decel_mps2);
  get("brake_decel_max_mps2", l.brake_decel_max_mps2);
  get("brake_rate_max_mps3", l.brake_rate_max_mps3);
  get("standstill_speed_mps", l.standstill_speed_mps);
  get("brake_hold_decel_mps2", l.brake_hold_decel_mps2);
  get("safe_stop_decel_mps2", l.safe_stop_decel_mps2);
  get("safe_stop_jerk_mps3", l.safe_stop_jerk_mps3);
  get("override_steer_torque_nm", l.override_steer_torque_nm);
  get("override_brake_pedal", l.override_brake_pedal);
  get("override_accel_pedal", l.override_accel_pedal);
  get("slow_speed_mps", l.slow_speed_mps);
  get("plausible_decel_mps2", l.plausible_decel_mps2);
  get("speed_mismatch_mps", l.speed_mismatch_mps);
  get("speed_mismatch_fraction", l.speed_mismatch_fraction);
  const auto milliseconds = [&](const char* name, safety::TimeNs& out) {
    if (node[name]) out = integer(node[name], std::string("limits.") + name) * safety::kMillisecond;
  };
  milliseconds("ecu_enable_grace_ms", l.ecu_enable_grace_ns);
  milliseconds("speed_mismatch_debounce_ms", l.speed_mismatch_debounce_ns);
  if (node["park_after_standstill_s"]) {
    l.park_after_standstill_ns = static_cast<safety::TimeNs>(std::llround(
        number(node["park_after_standstill_s"], "limits.park_after_standstill_s") * 1e9));
  }
  if (node["command_timeout_ms"]) {
    l.command_timeout_ns =
        integer(node["command_timeout_ms"], "limits.command_timeout_ms") * safety::kMillisecond;
  }
  if (node["feedback_lag_periods"]) {
    l.feedback_lag_periods =
        static_cast<int>(integer(node["feedback_lag_periods"], "limits.feedback_lag_periods"));
  }
  if (const auto table = node["steer_rate_table"]) {
    if (!table.IsSequence() || table.size() == 0) {
      fail(table, "limits.steer_rate_table", "expected a list of [speed_mps, max_rate_radps]");
    }
    l.steer_rate_table.clear();
    for (const auto& point : table) {
      if (!point.IsSequence() || point.size() != 2) {
        fail(point, "limits.steer_rate_table",
             fmt::format("expected [speed_mps, max_rate_radps], found {}", text(point)));
      }
      l.steer_rate_table.push_back({number(point[0], "limits.steer_rate_table"),
                                    number(point[1], "limits.steer_rate_table")});
    }
  }
}

// The hook configures the safety core's torque rule (Limits::steer_torque); the torque frame's
// period is filled once the command messages are known.
void Loader::load_hooks(const YAML::Node& node, safety::Limits& limits) const {
  require_map(node, "hooks");
  only_keys(node, "hooks", {"steer_torque_from_angle"});
  if (const auto h = node["steer_torque_from_angle"]) {
    const std::string key = "hooks.steer_torque_from_angle";
    require_map(h, key);
    only_keys(h, key,
              {"kp_per_rad", "max_torque", "max_rate_up", "max_rate_down", "driver_allowance",
               "driver_factor", "driver_torque_per_nm"});
    safety::SteerTorqueLimits hook;
    const auto need = [&](const char* name, double& out, bool positive) {
      if (!h[name]) fail(h, key, fmt::format("needs '{}'", name));
      out = number(h[name], key + "." + name);
      if (positive && !(out > 0.0)) {
        fail(h[name], key + "." + name, fmt::format("must be > 0, found {}", out));
      }
    };
    need("kp_per_rad", hook.kp_per_rad, true);
    need("max_torque", hook.max_torque, true);
    need("max_rate_up", hook.max_rate_up, true);
    need("max_rate_down", hook.max_rate_down, true);
    if (h["driver_allowance"]) need("driver_allowance", hook.driver_allowance, false);
    if (h["driver_factor"]) need("driver_factor", hook.driver_factor, true);
    if (h["driver_torque_per_nm"]) need("driver_torque_per_nm", hook.driver_torque_per_nm, true);
    limits.steer_torque = hook;
  }
}

// The one command message that carries the torque sets the torque rule's frame period (its
// rate limits are per frame); a torque field without the hook has nothing to compute it.
void Loader::bind_torque_frame(const YAML::Node& root, Profile& profile) const {
  const MessageSpec* torque_message = nullptr;
  for (const auto& spec : profile.commands) {
    const auto uses_torque = std::any_of(spec.fields.begin(), spec.fields.end(), [](auto& f) {
      return f.quantity == static_cast<int>(CommandQuantity::kSteerTorque);
    });
    if (!uses_torque) continue;
    const auto where = root["commands"][spec.name];
    if (!profile.limits.steer_torque) {
      fail(where, "commands." + spec.name,
           "maps steer_torque but hooks.steer_torque_from_angle is not configured");
    }
    if (torque_message) {
      fail(where, "commands." + spec.name,
           fmt::format("maps steer_torque, and so does {}: one torque message only (the "
                       "torque rate limits are per frame)",
                       torque_message->name));
    }
    torque_message = &spec;
  }
  if (profile.limits.steer_torque) {
    if (!torque_message) {
      fail(root["hooks"]["steer_torque_from_angle"], "hooks.steer_torque_from_angle",
           "no command message maps steer_torque");
    }
    profile.limits.steer_torque->frame_period_ns = torque_message->cycle_ns;
  }
}

Profile Loader::load(const LoadOptions& options) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path_.string());
  } catch (const YAML::BadFile&) {
    throw LoadError{fmt::format("{}: cannot read the profile file", path_.string())};
  } catch (const YAML::ParserException& e) {
    throw LoadError{
        fmt::format("{}:{}:{}: {}", path_.string(), e.mark.line + 1, e.mark.column + 1, e.msg)};
  }
  if (!root.IsMap()) throw LoadError{fmt::format("{}: expected a YAML mapping", path_.string())};
  only_keys(root, "",
            {"name", "description", "dbc", "dbc_strict", "tx_timing", "longitudinal", "limits",
             "commands", "reports", "hooks"});

  Profile profile;
  profile.yaml_path = path_;
  if (!root["name"]) fail(root, "name", "missing");
  profile.name = string(root["name"], "name");

  if (options.dbc_override) {
    profile.dbc_path = *options.dbc_override;
  } else {
    if (!root["dbc"]) fail(root, "dbc", "missing (or give a DBC path on the command line)");
    profile.dbc_path = path_.parent_path() / string(root["dbc"], "dbc");
  }
  bool strict = true;
  if (root["dbc_strict"]) strict = boolean(root["dbc_strict"], "dbc_strict");
  dbc::ParseOptions parse_options;
  parse_options.strict = strict;
  auto parsed = dbc::parse_file(profile.dbc_path, parse_options);
  if (!parsed) {
    const auto where = root["dbc"] ? root["dbc"] : root;
    fail(where, "dbc",
         fmt::format("cannot load {}: {}", profile.dbc_path.string(), parsed.error_message()));
  }
  auto db = std::make_shared<dbc::Database>(std::move(*parsed.database));

  if (const auto timing = root["tx_timing"]) {
    const std::string value = string(timing, "tx_timing");
    if (value == "on_command") {
      profile.tx_timing = TxTiming::kOnCommand;
    } else if (value != "periodic") {
      fail(timing, "tx_timing", fmt::format("must be periodic or on_command, found '{}'", value));
    }
  }
  if (const auto lon = root["longitudinal"]) {
    require_map(lon, "longitudinal");
    only_keys(lon, "longitudinal", {"propulsion_min_mps2"});
    if (lon["propulsion_min_mps2"]) {
      auto& floor = profile.limits.propulsion_min_mps2;
      floor = number(lon["propulsion_min_mps2"], "longitudinal.propulsion_min_mps2");
      if (floor > 0.0) {
        fail(lon["propulsion_min_mps2"], "longitudinal.propulsion_min_mps2",
             fmt::format("must be <= 0, found {}", floor));
      }
    }
  }
  if (root["limits"]) load_limits(root["limits"], profile.limits);
  if (root["hooks"]) load_hooks(root["hooks"], profile.limits);

  std::set<std::uint32_t> ids;
  for (const char* section : {"commands", "reports"}) {
    const bool command = std::string_view(section) == "commands";
    const auto node = root[section];
    if (!node) fail(root, section, "missing");
    require_map(node, section);
    for (const auto& kv : node) {
      auto spec = load_message(kv.first, kv.second, command, *db, section);
      if (!ids.insert(spec.message->dbc_id()).second) {
        fail(kv.first, std::string(section) + "." + spec.name, "message listed twice");
      }
      (command ? profile.commands : profile.reports).push_back(std::move(spec));
    }
  }
  if (profile.commands.empty()) fail(root["commands"], "commands", "needs at least one message");
  const bool reports_enable =
      std::any_of(profile.reports.begin(), profile.reports.end(), [](auto& m) {
        return std::any_of(m.fields.begin(), m.fields.end(), [](auto& f) {
          return f.quantity == static_cast<int>(ReportQuantity::kDbwEnabled);
        });
      });
  if (!reports_enable) {
    fail(root["reports"], "reports",
         "no field maps dbw_enabled (the safety core cross-checks the ECU's enable with its own)");
  }
  if (profile.reports.size() > safety::kMaxRxMessages) {
    fail(root["reports"], "reports",
         fmt::format("at most {} messages, found {}", safety::kMaxRxMessages,
                     profile.reports.size()));
  }
  bind_torque_frame(root, profile);

  // The counter/checksum bindings changed the messages: rebuild plans, then point at them.
  db->finalize();
  for (auto& list : {&profile.commands, &profile.reports}) {
    for (auto& spec : *list) {
      spec.message = db->find_message(spec.name);
      spec.counter_modulus = spec.message->plan().integrity.counter_modulus;
      if (spec.counter_signal.empty()) spec.counter_modulus = 0;
    }
  }
  profile.dbc = std::move(db);

  safety::Config config;
  config.period_ns = safety::kMillisecond;  // cycles are whole ms; zeusd checks its own period
  config.limits = profile.limits;
  config.rx = profile.rx_messages();
  config.tx_whitelist = profile.tx_whitelist();
  if (const auto problem = safety::validate(config)) {
    fail(root["limits"] ? root["limits"] : root, "limits", *problem);
  }
  return profile;
}

}  // namespace

std::optional<FaultKind> parse_fault_kind(std::string_view name) {
  static constexpr std::pair<std::string_view, FaultKind> kKinds[] = {
      {"generic", FaultKind::kGeneric},
      {"steer", FaultKind::kSteer},
      {"accel", FaultKind::kAccel},
      {"brake", FaultKind::kBrake},
      {"gear", FaultKind::kGear},
      {"cmd_timeout", FaultKind::kCmdTimeout},
      {"cmd_counter", FaultKind::kCmdCounter},
      {"cmd_checksum", FaultKind::kCmdChecksum},
  };
  for (const auto& [n, k] : kKinds) {
    if (n == name) return k;
  }
  return std::nullopt;
}

std::vector<safety::TxMessage> Profile::tx_whitelist() const {
  std::vector<safety::TxMessage> out;
  for (const auto& spec : commands) {
    out.push_back({spec.message->id, spec.message->extended,
                   static_cast<std::uint8_t>(spec.message->length), spec.min_interval_ns});
  }
  return out;
}

std::vector<safety::RxMessage> Profile::rx_messages() const {
  std::vector<safety::RxMessage> out;
  for (const auto& spec : reports) {
    out.push_back({spec.name, spec.cycle_ns, static_cast<std::uint32_t>(spec.counter_modulus),
                   !spec.checksum_scheme.empty()});
  }
  return out;
}

const MessageSpec* Profile::find_command(std::string_view message_name) const {
  for (const auto& spec : commands) {
    if (spec.name == message_name) return &spec;
  }
  return nullptr;
}

const MessageSpec* Profile::find_report(std::string_view message_name) const {
  for (const auto& spec : reports) {
    if (spec.name == message_name) return &spec;
  }
  return nullptr;
}

dbc::Result<Profile> load_profile(const std::filesystem::path& yaml_path,
                                  const LoadOptions& options) {
  try {
    return Loader(yaml_path).load(options);
  } catch (const LoadError& e) {
    return dbc::Error{e.message};
  } catch (const YAML::Exception& e) {
    return dbc::Error{
        fmt::format("{}:{}:{}: {}", yaml_path.string(), e.mark.line + 1, e.mark.column + 1, e.msg)};
  }
}

std::filesystem::path shipped_profile_dir() {
  return ZEUS_PROFILE_DIR;
}

std::filesystem::path shipped_profile(std::string_view name) {
  return shipped_profile_dir() / (std::string(name) + ".yaml");
}

}  // namespace zeus::vehicle
