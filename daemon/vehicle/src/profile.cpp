#include "zeus/vehicle_adapter/profile.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "zeus/safety/core.hpp"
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
  void load_longitudinal(const YAML::Node& node, safety::Limits& limits) const;
  void load_limits(const YAML::Node& node, safety::Limits& limits) const;
  void load_hooks(const YAML::Node& node, safety::Limits& limits) const;
  void bind_torque_frame(const YAML::Node& root, SafetyProfile& profile) const;
  void check_core_capacity(const YAML::Node& root, const vehicle::Profile& car) const;
};

void Loader::load_longitudinal(const YAML::Node& lon, safety::Limits& limits) const {
  require_map(lon, "longitudinal");
  only_keys(lon, "longitudinal", {"propulsion_min_mps2"});
  if (lon["propulsion_min_mps2"]) {
    auto& floor = limits.propulsion_min_mps2;
    floor = number(lon["propulsion_min_mps2"], "longitudinal.propulsion_min_mps2");
    if (floor > 0.0) {
      fail(lon["propulsion_min_mps2"], "longitudinal.propulsion_min_mps2",
           fmt::format("must be <= 0, found {}", floor));
    }
  }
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
  if (const auto lon = root["longitudinal"]) load_longitudinal(lon, profile.limits);
  if (root["limits"]) load_limits(root["limits"], profile.limits);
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
