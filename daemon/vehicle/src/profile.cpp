#include "zeus/vehicle_adapter/profile.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "zeus/safety/core.hpp"
#include "zeus/safety/limit_table.hpp"
#include "zeus/vehicle/profile_reader.hpp"

namespace zeus::vehicle_adapter {
namespace {

using vehicle::CommandQuantity;
using vehicle::MessageSpec;
using vehicle::ReportQuantity;

// The safety core's sections of a profile file whose car's side is already loaded: the same
// file, read again with the same strict reader.
class Loader : vehicle::ProfileReader {
 public:
  using vehicle::ProfileReader::ProfileReader;

  SafetyProfile load(vehicle::Profile car);

 private:
  void load_table_limits(const YAML::Node& root, safety::Limits& limits) const;
  void load_steer_rate_table(const YAML::Node& table, safety::Limits& limits) const;
  void load_hooks(const YAML::Node& node, safety::Limits& limits) const;
  void bind_torque_frame(const YAML::Node& root, SafetyProfile& profile) const;
  void check_core_capacity(const YAML::Node& root, const vehicle::Profile& car) const;
};

// The sections of the limit table (limits:, longitudinal:): their keys are the table's, each
// value is read in the unit the table gives, and every limit is checked against its range at
// its own key once all are read (some ranges depend on other limits).
void Loader::load_table_limits(const YAML::Node& root, safety::Limits& limits) const {
  for (const std::string_view section : {"limits", "longitudinal"}) {
    const auto node = root[std::string(section)];
    if (!node) continue;
    require_map(node, std::string(section));
    std::vector<std::string_view> allowed;
    for (const auto& spec : safety::kLimitTable) {
      if (spec.section == section) allowed.push_back(spec.key);
    }
    if (section == "limits") allowed.push_back("steer_rate_table");  // a list, read below
    only_keys(node, std::string(section), allowed);
  }

  safety::LimitValues values = safety::limit_values(limits);  // the defaults
  std::array<std::optional<YAML::Node>, safety::kLimitCount> written;
  for (std::size_t i = 0; i < safety::kLimitCount; ++i) {
    const auto& spec = safety::kLimitTable[i];
    const auto section = root[std::string(spec.section)];
    if (!section || !section[std::string(spec.key)]) continue;
    const auto node = section[std::string(spec.key)];
    const std::string key = fmt::format("{}.{}", spec.section, spec.key);
    const double value = spec.whole ? static_cast<double>(integer(node, key)) : number(node, key);
    values[i] = value * spec.to_member;
    written[i].emplace(node);
  }
  for (std::size_t i = 0; i < safety::kLimitCount; ++i) {
    const auto problem = safety::check_limit(i, values);
    if (!problem) continue;
    const auto& spec = safety::kLimitTable[i];
    const std::string key = fmt::format("{}.{}", spec.section, spec.key);
    if (written[i]) fail(*written[i], key, *problem);
    // Not in the file: its default is out of the range another limit of the file set.
    const auto section = root[std::string(spec.section)];
    fail(section ? section : root, key, *problem + " (not in the file: the default)");
  }
  safety::set_limits(values, limits);
}

void Loader::load_steer_rate_table(const YAML::Node& table, safety::Limits& l) const {
  if (!table.IsSequence() || table.size() == 0) {
    fail(table, "limits.steer_rate_table", "expected a list of [speed_mps, max_rate_radps]");
  }
  l.steer_rate_table.clear();
  for (const auto& point : table) {
    if (!point.IsSequence() || point.size() != 2) {
      fail(point, "limits.steer_rate_table",
           fmt::format("expected [speed_mps, max_rate_radps], found {}", text(point)));
    }
    l.steer_rate_table.push_back(
        {number(point[0], "limits.steer_rate_table"), number(point[1], "limits.steer_rate_table")});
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
void Loader::bind_torque_frame(const YAML::Node& root, SafetyProfile& profile) const {
  const MessageSpec* torque_message = nullptr;
  for (const auto& spec : profile.car.commands) {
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

// What the core can hold: a command message's fields are read back into a fixed list, the
// reports are checked in a fixed table, and the ECU's enable is always cross-checked.
void Loader::check_core_capacity(const YAML::Node& root, const vehicle::Profile& car) const {
  for (const auto& spec : car.commands) {
    if (spec.fields.size() > safety::kMaxTxValues) {
      const std::string key = "commands." + spec.name + ".fields";
      fail(root["commands"][spec.name]["fields"], key,
           fmt::format("at most {} fields (what the TX decode check reads back), found {}",
                       safety::kMaxTxValues, spec.fields.size()));
    }
  }
  const bool reports_enable = std::any_of(car.reports.begin(), car.reports.end(), [](auto& m) {
    return std::any_of(m.fields.begin(), m.fields.end(), [](auto& f) {
      return f.quantity == static_cast<int>(ReportQuantity::kDbwEnabled);
    });
  });
  if (!reports_enable) {
    fail(root["reports"], "reports",
         "no field maps dbw_enabled (the safety core cross-checks the ECU's enable with its own)");
  }
  if (car.reports.size() > safety::kMaxRxMessages) {
    fail(root["reports"], "reports",
         fmt::format("at most {} messages, found {}", safety::kMaxRxMessages, car.reports.size()));
  }
}

SafetyProfile Loader::load(vehicle::Profile car) {
  const YAML::Node root = load_root();
  SafetyProfile profile;
  profile.car = std::move(car);
  load_table_limits(root, profile.limits);
  if (root["limits"] && root["limits"]["steer_rate_table"]) {
    load_steer_rate_table(root["limits"]["steer_rate_table"], profile.limits);
  }
  if (root["hooks"]) load_hooks(root["hooks"], profile.limits);
  check_core_capacity(root, profile.car);
  bind_torque_frame(root, profile);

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

std::vector<safety::TxMessage> SafetyProfile::tx_whitelist() const {
  std::vector<safety::TxMessage> out;
  for (const auto& spec : car.commands) {
    out.push_back({spec.message->id, spec.message->extended,
                   static_cast<std::uint8_t>(spec.message->length), spec.min_interval_ns});
  }
  return out;
}

std::vector<safety::RxMessage> SafetyProfile::rx_messages() const {
  std::vector<safety::RxMessage> out;
  for (const auto& spec : car.reports) {
    out.push_back({spec.name, spec.cycle_ns, static_cast<std::uint32_t>(spec.counter_modulus),
                   !spec.checksum_scheme.empty()});
  }
  return out;
}

dbc::Result<SafetyProfile> load_profile(const std::filesystem::path& yaml_path,
                                        const vehicle::LoadOptions& options) {
  auto car = vehicle::load_profile(yaml_path, options);
  if (!car) return dbc::Error{car.error_message()};
  return vehicle::load_or_error<SafetyProfile>(
      yaml_path, [&] { return Loader(yaml_path).load(std::move(car).value()); });
}

}  // namespace zeus::vehicle_adapter
