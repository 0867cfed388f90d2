#include "zeus/vehicle/profile.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <optional>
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

using hal::YamlList;
using hal::YamlMap;

class Loader {
 public:
  explicit Loader(std::filesystem::path path) : path_(std::move(path)), file_(path_.string()) {}

  Profile load(const LoadOptions& options);

 private:
  MessageSpec load_message(YamlMap& section, const YAML::Node& key_node, bool command,
                           dbc::Database& db) const;
  FieldSpec load_field(YamlMap& fields, const YAML::Node& key_node, bool command,
                       const dbc::Message& message) const;
  void load_table(YamlMap& field, FieldSpec& spec) const;
  void load_map(YamlMap& field, FieldSpec& spec, bool command, bool is_gear,
                bool is_brake_state) const;
  static void load_ecu_settings(YamlMap& root, EcuSettings& ecu);

  std::filesystem::path path_;
  std::string file_;
};

int gear_value(std::string_view name) {
  const auto gear = parse_gear(name);
  return gear ? static_cast<int>(*gear) : -1;
}

int brake_state_value(std::string_view name) {
  static constexpr std::string_view kNames[] = {"released", "braking", "holding"};
  for (int i = 0; i < 3; ++i) {
    if (kNames[i] == name) return i;
  }
  return -1;
}

FieldSpec Loader::load_field(YamlMap& fields, const YAML::Node& key_node, bool command,
                             const dbc::Message& message) const {
  FieldSpec spec;
  spec.signal = key_node.Scalar();
  const std::string key = fields.key_path(spec.signal);
  const auto index = message.signal_index(spec.signal);
  if (!index) {
    fail_at(file_, key_node, key,
            fmt::format("message {} has no signal '{}'", message.name, spec.signal));
  }
  spec.signal_index = *index;

  // `Signal: quantity`, or a mapping saying more.
  const YAML::Node node = fields.child(spec.signal);
  std::optional<YamlMap> field;
  std::string quantity;
  bool has_quantity = false;
  if (node.IsScalar()) {
    quantity = node.Scalar();
    has_quantity = true;
  } else {
    field.emplace(file_, node, key);
    double constant = 0.0;
    if (field->number("value", constant)) {
      if (!command) field->fail("value", "constants are for command fields only");
      spec.constant = constant;
    }
    has_quantity = field->text(command ? "from" : "to", quantity);
    if (command && field->has("to")) field->fail("to", "command fields use 'from'");
    if (!command && field->has("from")) field->fail("from", "report fields use 'to'");
  }
  const auto fail_quantity = [&](const std::string& problem) {
    if (field) field->fail(command ? "from" : "to", problem);
    fields.fail(spec.signal, problem);
  };
  bool is_gear = false;
  bool is_brake_state = false;
  if (!spec.constant) {
    if (!has_quantity)
      fail_at(file_, node, key, command ? "needs 'from' or 'value'" : "needs 'to'");
    if (command) {
      const auto q = parse_command_quantity(quantity);
      if (!q) fail_quantity("unknown command quantity");
      spec.quantity = static_cast<int>(*q);
      is_gear = *q == CommandQuantity::kGear;
      is_brake_state = *q == CommandQuantity::kBrakeState;
    } else {
      const auto q = parse_report_quantity(quantity);
      if (!q) fail_quantity("unknown report quantity");
      spec.quantity = static_cast<int>(*q);
      is_gear = *q == ReportQuantity::kGear;
    }
  }
  if (field) {
    field->flag("raw", spec.raw);
    field->flag("invert", spec.invert);
    if (field->number("scale", spec.scale) && spec.scale == 0.0) {
      field->fail("scale", "must not be 0");
    }
    double threshold = 0.0;
    if (field->number("threshold", threshold)) spec.threshold = threshold;
    std::string fault;
    if (field->text("fault", fault)) {
      const auto kind = parse_fault_kind(fault);
      if (!kind) field->fail("fault", "unknown fault kind");
      spec.fault = *kind;
    }
    load_table(*field, spec);
    load_map(*field, spec, command, is_gear, is_brake_state);
    field->finish();
  }
  if ((is_gear || is_brake_state) && spec.map.empty()) {
    fail_at(file_, node, key, "gear and brake_state need a 'map' from names to signal values");
  }
  return spec;
}

void Loader::load_table(YamlMap& field, FieldSpec& spec) const {
  const auto table = field.list("table");
  if (!table) return;
  if (table->size() < 2) {
    field.fail("table", "expected a list of at least two [quantity, value] pairs");
  }
  for (std::size_t i = 0; i < table->size(); ++i) {
    const YAML::Node point = table->node()[i];
    if (!point.IsSequence() || point.size() != 2) table->fail(i, "expected [quantity, value]");
    const YamlList pair(file_, point, table->key_path(i));
    spec.table.emplace_back(pair.number(0), pair.number(1));
  }
  for (std::size_t i = 1; i < spec.table.size(); ++i) {
    const bool q_up = spec.table[i].first > spec.table[i - 1].first;
    const double dv = spec.table[i].second - spec.table[i - 1].second;
    const double dv0 = spec.table[1].second - spec.table[0].second;
    if (!q_up || dv == 0.0 || (dv > 0.0) != (dv0 > 0.0)) {
      table->fail(i,
                  "quantities must increase and values be strictly monotonic (the table is "
                  "inverted when decoding)");
    }
  }
  for (const auto& [q, v] : spec.table) spec.inverse_table.emplace_back(v, q);
  std::sort(spec.inverse_table.begin(), spec.inverse_table.end());
}

// Enumerations: quantity value (a gear or brake-state name, else a number) -> signal value(s).
void Loader::load_map(YamlMap& field, FieldSpec& spec, bool command, bool is_gear,
                      bool is_brake_state) const {
  auto map = field.map("map");
  if (!map) return;
  for (const auto& entry : map->node()) {
    const std::string name = entry.first.Scalar();
    int q = 0;
    if (is_gear) {
      q = gear_value(name);
      if (q < 0)
        fail_at(file_, entry.first, field.key_path("map"), fmt::format("unknown gear '{}'", name));
    } else if (is_brake_state) {
      q = brake_state_value(name);
      if (q < 0) {
        fail_at(file_, entry.first, field.key_path("map"),
                fmt::format("unknown brake state '{}'", name));
      }
    } else {
      q = static_cast<int>(whole_number(file_, entry.first, map->key_path(name)));
    }
    const YAML::Node value = map->child(name);
    if (value.IsSequence()) {
      if (command) map->fail(name, "a command maps to one value");
      const YamlList values(file_, value, map->key_path(name));
      for (std::size_t i = 0; i < values.size(); ++i) {
        spec.map.emplace_back(q, whole_number(file_, value[i], values.key_path(i)));
      }
    } else {
      spec.map.emplace_back(q, whole_number(file_, value, map->key_path(name)));
    }
  }
  map->finish();  // a name given twice
  if (spec.map.empty()) field.fail("map", "must not be empty");
  // A map always talks raw values: DBC enumerations are raw integers.
  spec.raw = true;
}

MessageSpec Loader::load_message(YamlMap& section, const YAML::Node& key_node, bool command,
                                 dbc::Database& db) const {
  MessageSpec spec;
  spec.name = key_node.Scalar();
  const std::string key = section.key_path(spec.name);
  const auto* message = db.find_message(spec.name);
  if (!message) fail_at(file_, key_node, key, fmt::format("no message '{}' in the DBC", spec.name));
  spec.message = message;
  YamlMap node(file_, section.child(spec.name), key);

  dbc::IntegritySpec integrity;
  if (node.text("counter", integrity.counter_signal) &&
      !message->find_signal(integrity.counter_signal)) {
    node.fail("counter", fmt::format("message {} has no such signal", spec.name));
  }
  if (auto checksum = node.map("checksum")) {
    checksum->require("signal");
    checksum->require("scheme");
    checksum->text("signal", integrity.checksum_signal);
    checksum->text("scheme", integrity.checksum_scheme);
    if (!dbc::ChecksumRegistry::instance().find(integrity.checksum_scheme)) {
      std::string known;
      for (const auto& n : dbc::ChecksumRegistry::instance().names()) {
        known += (known.empty() ? "" : ", ") + n;
      }
      checksum->fail("scheme", "unknown scheme; known: " + known);
    }
    checksum->finish();
  }
  if (!integrity.counter_signal.empty() || !integrity.checksum_signal.empty()) {
    const auto bound = db.configure_integrity(spec.name, integrity);
    if (!bound) fail_at(file_, node.node(), key, bound.error_message());
  }
  spec.counter_signal = integrity.counter_signal;
  spec.checksum_signal = integrity.checksum_signal;
  spec.checksum_scheme = integrity.checksum_scheme;

  std::int64_t cycle_ms = 0;
  if (whole_number(node, "cycle_ms", cycle_ms)) {
    if (cycle_ms <= 0 || cycle_ms > 10000) node.fail("cycle_ms", "must be in 1..10000 ms");
    spec.cycle_ns = cycle_ms * 1'000'000;
  } else if (message->cycle_time_ms && *message->cycle_time_ms > 0) {
    spec.cycle_ns = static_cast<std::int64_t>(*message->cycle_time_ms) * 1'000'000;
  } else {
    fail_at(file_, node.node(), key,
            "the DBC gives no GenMsgCycleTime for this message: set cycle_ms");
  }
  // The allowed transmit rate the core enforces. Half the cycle by default: zeusd never steps
  // sooner than half a control period after the previous step, so a message sent every n-th
  // step leaves at least n half periods apart.
  spec.min_interval_ns = spec.cycle_ns / 2;
  double interval_ms = 0.0;
  if (node.number("min_interval_ms", interval_ms)) {
    if (!command) node.fail("min_interval_ms", "only command messages are sent");
    if (!(interval_ms > 0.0) || interval_ms * 1e6 > static_cast<double>(spec.cycle_ns)) {
      node.fail("min_interval_ms", fmt::format("must be > 0 and at most the cycle ({} ms)",
                                               static_cast<double>(spec.cycle_ns) / 1e6));
    }
    spec.min_interval_ns = std::llround(interval_ms * 1e6);
  }

  node.require("fields");
  auto fields = node.map("fields");
  for (const auto& entry : fields->node()) {
    spec.fields.push_back(load_field(*fields, entry.first, command, *message));
    const auto& name = spec.fields.back().signal;
    if (name == spec.counter_signal || name == spec.checksum_signal) {
      fail_at(file_, entry.first, fields->key_path(name),
              "is the counter/checksum signal; do not map it");
    }
  }
  fields->finish();  // a signal given twice
  node.finish();
  return spec;
}

// The few values the car's own side takes from the safety core's sections (EcuSettings): each
// must be a number here; the daemon's loader checks those sections' keys and ranges.
void Loader::load_ecu_settings(YamlMap& root, EcuSettings& ecu) {
  if (const YAML::Node node = root.child("limits"); node.IsMap()) {
    YamlMap limits(root.file(), node, "limits");
    limits.number("steer_ratio", ecu.steer_ratio);
    limits.number("override_steer_torque_nm", ecu.override_steer_torque_nm);
  }
  if (const YAML::Node node = root.child("hooks"); node.IsMap()) {
    YamlMap hooks(root.file(), node, "hooks");
    if (const YAML::Node hook = hooks.child("steer_torque_from_angle"); hook.IsMap()) {
      YamlMap torque(root.file(), hook, "hooks.steer_torque_from_angle");
      double max_torque = 0.0;
      if (torque.number("max_torque", max_torque)) ecu.steer_torque_max = max_torque;
    }
  }
}

Profile Loader::load(const LoadOptions& options) {
  YamlMap root = read_profile_root(path_);
  // limits, longitudinal and hooks are the safety core's: the daemon's loader reads them.
  for (const char* key : {"name", "description", "dbc", "dbc_supplied_by_user", "dbc_strict",
                          "tx_timing", "longitudinal", "limits", "commands", "reports", "hooks"}) {
    root.child(key);
  }
  root.finish();

  Profile profile;
  profile.yaml_path = path_;
  root.require("name");
  root.text("name", profile.name);
  if (profile.name.empty()) root.fail("name", "must not be empty");

  // A profile names its DBC (relative to itself, inside the tree it ships in) or says that the
  // user supplies it: a file of another project, never a path outside the installation.
  std::string supplied;
  if (root.text("dbc_supplied_by_user", supplied)) {
    if (supplied.empty()) root.fail("dbc_supplied_by_user", "must say which DBC the user gives");
    if (root.has("dbc")) root.fail("dbc", "not with dbc_supplied_by_user (the user gives the DBC)");
  }
  if (options.dbc_override) {
    profile.dbc_path = *options.dbc_override;
  } else if (!supplied.empty()) {
    root.fail("dbc_supplied_by_user",
              fmt::format("this profile's DBC is supplied by the user ({}) and none was given: {}",
                          supplied, options.dbc_how));
  } else {
    root.require("dbc", "or give a DBC path on the command line");
    std::string dbc;
    root.text("dbc", dbc);
    if (dbc.empty()) root.fail("dbc", "must not be empty");
    profile.dbc_path = path_.parent_path() / dbc;
  }
  dbc::ParseOptions parse_options;
  root.flag("dbc_strict", parse_options.strict);
  auto parsed = dbc::parse_file(profile.dbc_path, parse_options);
  if (!parsed) {
    root.fail("dbc",
              fmt::format("cannot load {}: {}", profile.dbc_path.string(), parsed.error_message()));
  }
  auto db = std::make_shared<dbc::Database>(std::move(*parsed.database));

  std::string timing;
  if (root.text("tx_timing", timing, {"periodic", "on_command"}) && timing == "on_command") {
    profile.tx_timing = TxTiming::kOnCommand;
  }
  load_ecu_settings(root, profile.ecu);

  std::set<std::uint32_t> ids;
  for (const char* section_key : {"commands", "reports"}) {
    const bool command = std::string_view(section_key) == "commands";
    root.require(section_key);
    auto section = root.map(section_key);
    for (const auto& entry : section->node()) {
      auto spec = load_message(*section, entry.first, command, *db);
      if (!ids.insert(spec.message->dbc_id()).second) {
        fail_at(file_, entry.first, section->key_path(spec.name), "message listed twice");
      }
      (command ? profile.commands : profile.reports).push_back(std::move(spec));
    }
    section->finish();  // a message given twice in one section
  }
  if (profile.commands.empty()) root.fail("commands", "needs at least one message");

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

namespace {
constexpr std::pair<std::string_view, FaultKind> kFaultKinds[] = {
    {"generic", FaultKind::kGeneric},
    {"steer", FaultKind::kSteer},
    {"accel", FaultKind::kAccel},
    {"brake", FaultKind::kBrake},
    {"gear", FaultKind::kGear},
    {"cmd_timeout", FaultKind::kCmdTimeout},
    {"cmd_counter", FaultKind::kCmdCounter},
    {"cmd_checksum", FaultKind::kCmdChecksum},
};
}  // namespace

std::optional<FaultKind> parse_fault_kind(std::string_view name) {
  for (const auto& [n, k] : kFaultKinds) {
    if (n == name) return k;
  }
  return std::nullopt;
}

std::string_view to_string(FaultKind kind) {
  for (const auto& [n, k] : kFaultKinds) {
    if (k == kind) return n;
  }
  return "?";
}

const MessageSpec* Profile::find_command(std::string_view message_name) const {
  for (const auto& spec : commands) {
    if (spec.name == message_name) return &spec;
  }
  return nullptr;
}

bool Profile::commands_quantity(CommandQuantity quantity) const {
  for (const auto& spec : commands)
    for (const auto& field : spec.fields)
      if (field.quantity == static_cast<int>(quantity)) return true;
  return false;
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
  // Installed: beside the executable's prefix (bin/../share/zeus/daemon/profiles), so a
  // package never reads the tree it was built from; in the build tree: the source's profiles.
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share/zeus/daemon/profiles";
    if (std::filesystem::is_directory(installed, ec)) return installed;
  }
  return ZEUS_PROFILE_DIR;
}

std::filesystem::path shipped_profile(std::string_view name) {
  return shipped_profile_dir() / (std::string(name) + ".yaml");
}

}  // namespace zeus::vehicle
