#include "zeus/vehicle_adapter/profile.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "zeus/hal/yaml_reader.hpp"
#include "zeus/safety/core.hpp"
#include "zeus/safety/limit_table.hpp"
#include "zeus/vehicle/profile_reader.hpp"

namespace zeus::vehicle_adapter {
namespace {

using hal::YamlList;
using hal::YamlMap;
using vehicle::CommandQuantity;
using vehicle::fail_at;
using vehicle::MessageSpec;
using vehicle::ReportQuantity;

// The safety core's sections of a profile file whose car's side is already loaded: the same
// file, read again with the same strict reader.
class Loader {
 public:
  explicit Loader(const std::filesystem::path& path) : file_(path.string()), path_(path) {}

  SafetyProfile load(vehicle::Profile car);

 private:
  void load_table_limits(YamlMap& root, safety::Limits& limits) const;
  void load_steer_rate_table(const YamlList& table, safety::Limits& limits) const;
  static void load_hooks(YamlMap& hooks, safety::Limits& limits);
  void bind_torque_frame(const YAML::Node& root, SafetyProfile& profile) const;
  void check_core_capacity(const YAML::Node& root, const vehicle::Profile& car) const;

  std::string file_;
  std::filesystem::path path_;
};

// The sections of the limit table (limits:, longitudinal:): their keys are the table's, each
// value is read in the unit the table gives, and every limit is checked against its range at
// its own key once all are read (some ranges depend on other limits).
void Loader::load_table_limits(YamlMap& root, safety::Limits& limits) const {
  std::vector<std::pair<std::string_view, YamlMap>> sections;
  for (const std::string_view name : {"limits", "longitudinal"}) {
    auto section = root.map(name);
    if (!section) continue;
    for (const auto& spec : safety::kLimitTable) {
      if (spec.section == name) section->child(spec.key);
    }
    if (name == "limits") {
      if (const auto table = section->list("steer_rate_table")) {
        load_steer_rate_table(*table, limits);
      }
    }
    section->finish();
    sections.emplace_back(name, std::move(*section));
  }
  const auto section_of = [&](std::string_view name) -> YamlMap* {
    for (auto& [n, map] : sections) {
      if (n == name) return &map;
    }
    return nullptr;
  };

  safety::LimitValues values = safety::limit_values(limits);  // the defaults
  std::array<std::optional<YAML::Node>, safety::kLimitCount> written;
  for (std::size_t i = 0; i < safety::kLimitCount; ++i) {
    const auto& spec = safety::kLimitTable[i];
    YamlMap* section = section_of(spec.section);
    if (!section) continue;
    double value = 0.0;
    if (spec.whole) {
      std::int64_t whole = 0;
      if (!vehicle::whole_number(*section, spec.key, whole)) continue;
      value = static_cast<double>(whole);
    } else if (!section->number(spec.key, value)) {
      continue;
    }
    values[i] = value * spec.to_member;
    written[i].emplace(section->child(spec.key));
  }
  for (std::size_t i = 0; i < safety::kLimitCount; ++i) {
    const auto valid = safety::check_limit(i, values);
    if (valid) continue;
    const std::string& problem = valid.error_message();
    // The problem states the value in the table's unit: it is not repeated.
    const auto& spec = safety::kLimitTable[i];
    const std::string key = fmt::format("{}.{}", spec.section, spec.key);
    if (written[i]) fail_at(file_, *written[i], key, problem);
    // Not in the file: its default is out of the range another limit of the file set.
    const YamlMap* section = section_of(spec.section);
    fail_at(file_, section ? section->node() : root.node(), key,
            problem + " (not in the file: the default)");
  }
  safety::set_limits(values, limits);
}

void Loader::load_steer_rate_table(const YamlList& table, safety::Limits& l) const {
  if (table.size() == 0) table.fail("expected a list of [speed_mps, max_rate_radps]");
  l.steer_rate_table.clear();
  for (std::size_t i = 0; i < table.size(); ++i) {
    const YAML::Node point = table.node()[i];
    if (!point.IsSequence() || point.size() != 2) {
      table.fail(i, "expected [speed_mps, max_rate_radps]");
    }
    const YamlList pair(file_, point, table.key_path(i));
    l.steer_rate_table.push_back({pair.number(0), pair.number(1)});
  }
}

// The hook configures the safety core's torque rule (Limits::steer_torque); the torque frame's
// period is filled once the command messages are known.
void Loader::load_hooks(YamlMap& hooks, safety::Limits& limits) {
  if (auto h = hooks.map("steer_torque_from_angle")) {
    safety::SteerTorqueLimits hook;
    const auto read = [&](const char* name, double& out, bool required, bool positive) {
      if (required) h->require(name);
      if (h->number(name, out) && positive && !(out > 0.0)) h->fail(name, "must be > 0");
    };
    for (const auto& field : safety::kSteerTorqueFields) {
      read(field.key, hook.*field.member, field.required, !field.zero_ok);
    }
    h->finish();
    limits.steer_torque = hook;
  }
  hooks.finish();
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
      fail_at(file_, where, "commands." + spec.name,
              "maps steer_torque but hooks.steer_torque_from_angle is not configured");
    }
    if (torque_message) {
      fail_at(file_, where, "commands." + spec.name,
              fmt::format("maps steer_torque, and so does {}: one torque message only (the "
                          "torque rate limits are per frame)",
                          torque_message->name));
    }
    torque_message = &spec;
  }
  if (profile.limits.steer_torque) {
    if (!torque_message) {
      fail_at(file_, root["hooks"]["steer_torque_from_angle"], "hooks.steer_torque_from_angle",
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
      fail_at(file_, root["commands"][spec.name]["fields"], key,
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
    fail_at(
        file_, root["reports"], "reports",
        "no field maps dbw_enabled (the safety core cross-checks the ECU's enable with its own)");
  }
  if (car.reports.size() > safety::kMaxRxMessages) {
    fail_at(
        file_, root["reports"], "reports",
        fmt::format("at most {} messages, found {}", safety::kMaxRxMessages, car.reports.size()));
  }
}

SafetyProfile Loader::load(vehicle::Profile car) {
  YamlMap root = vehicle::read_profile_root(path_);
  SafetyProfile profile;
  profile.car = std::move(car);
  load_table_limits(root, profile.limits);
  if (auto hooks = root.map("hooks")) load_hooks(*hooks, profile.limits);
  check_core_capacity(root.node(), profile.car);
  bind_torque_frame(root.node(), profile);

  // Cycles are whole ms; zeusd checks its own period.
  const safety::Config config = profile.core_config(safety::kMillisecond);
  if (const auto valid = safety::validate(config); !valid) {
    const YAML::Node limits = root.node()["limits"];
    fail_at(file_, limits ? limits : root.node(), "limits", valid.error_message());
  }
  return profile;
}

}  // namespace

safety::Config SafetyProfile::core_config(safety::TimeNs period_ns) const {
  safety::Config config;
  config.period_ns = period_ns;
  config.limits = limits;
  config.rx = rx_messages();
  config.tx_whitelist = tx_whitelist();
  return config;
}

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
