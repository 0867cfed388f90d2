#include "zeus/vehicle/profile.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "zeus/dbc/integrity.hpp"
#include "zeus/dbc/parser.hpp"
#include "zeus/vehicle/gear.hpp"
#include "zeus/vehicle/profile_reader.hpp"

#ifndef ZEUS_PROFILE_DIR
#define ZEUS_PROFILE_DIR "daemon/profiles"
#endif

namespace zeus::vehicle {
namespace {

class Loader : ProfileReader {
 public:
  using ProfileReader::ProfileReader;

  Profile load(const LoadOptions& options);

 private:
  MessageSpec load_message(const YAML::Node& key_node, const YAML::Node& node, bool command,
                           dbc::Database& db, const std::string& section) const;
  FieldSpec load_field(const YAML::Node& key_node, const YAML::Node& node, bool command,
                       const dbc::Message& message, const std::string& key) const;
  void load_ecu_settings(const YAML::Node& root, EcuSettings& ecu) const;
};

int gear_value(std::string_view name) {
  static constexpr std::pair<std::string_view, Gear> kNames[] = {
      {"none", Gear::kNone},       {"park", Gear::kPark},   {"reverse", Gear::kReverse},
      {"neutral", Gear::kNeutral}, {"drive", Gear::kDrive},
  };
  for (const auto& [n, gear] : kNames) {
    if (n == name) return static_cast<int>(gear);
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

// The few values the car's own side takes from the safety core's sections (EcuSettings): each
// must be a number here; the daemon's loader checks those sections' keys and ranges.
void Loader::load_ecu_settings(const YAML::Node& root, EcuSettings& ecu) const {
  if (const auto limits = root["limits"]; limits && limits.IsMap()) {
    if (limits["steer_ratio"]) {
      ecu.steer_ratio = number(limits["steer_ratio"], "limits.steer_ratio");
    }
    if (limits["override_steer_torque_nm"]) {
      ecu.override_steer_torque_nm =
          number(limits["override_steer_torque_nm"], "limits.override_steer_torque_nm");
    }
  }
  if (const auto hooks = root["hooks"]; hooks && hooks.IsMap()) {
    const auto hook = hooks["steer_torque_from_angle"];
    if (hook && hook.IsMap() && hook["max_torque"]) {
      ecu.steer_torque_max = number(hook["max_torque"], "hooks.steer_torque_from_angle.max_torque");
    }
  }
}

Profile Loader::load(const LoadOptions& options) {
  const YAML::Node root = load_root();
  // limits, longitudinal and hooks are the safety core's: the daemon's loader reads them.
  only_keys(root, "",
            {"name", "description", "dbc", "dbc_strict", "tx_timing", "longitudinal", "limits",
             "commands", "reports", "hooks"});

  Profile profile;
  profile.yaml_path = path();
  if (!root["name"]) fail(root, "name", "missing");
  profile.name = string(root["name"], "name");

  if (options.dbc_override) {
    profile.dbc_path = *options.dbc_override;
  } else {
    if (!root["dbc"]) fail(root, "dbc", "missing (or give a DBC path on the command line)");
    profile.dbc_path = path().parent_path() / string(root["dbc"], "dbc");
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
  load_ecu_settings(root, profile.ecu);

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
  return load_or_error<Profile>(yaml_path, [&] { return Loader(yaml_path).load(options); });
}

std::filesystem::path shipped_profile_dir() {
  return ZEUS_PROFILE_DIR;
}

std::filesystem::path shipped_profile(std::string_view name) {
  return shipped_profile_dir() / (std::string(name) + ".yaml");
}

}  // namespace zeus::vehicle
