// A vehicle profile, the car's side: a DBC plus a YAML file saying which messages carry the
// commands and the reports, how each signal maps to a quantity, and the counter/checksum
// schemes. Loaded once, validated with errors naming file:line:col, key and value. The same
// file's `limits:`, `longitudinal:` and `hooks:` sections belong to the safety core: the
// daemon's loader (zeus/vehicle_adapter/profile.hpp) reads and validates them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "zeus/dbc/model.hpp"
#include "zeus/dbc/result.hpp"
#include "zeus/vehicle/ecu_defaults.hpp"
#include "zeus/vehicle/quantity.hpp"

namespace zeus::vehicle {

// ECU fault kinds a `fault` report field can carry (the simulator sets the matching one).
enum class FaultKind : std::uint8_t {
  kGeneric,
  kSteer,
  kAccel,
  kBrake,
  kGear,
  kCmdTimeout,
  kCmdCounter,
  kCmdChecksum,
};
std::optional<FaultKind> parse_fault_kind(std::string_view name);
std::string_view to_string(FaultKind kind);

// How one DBC signal relates to one quantity. Numeric mapping, in this order of precedence:
//   constant (commands only), map (enumerations), threshold (report booleans), table
//   (piecewise-linear quantity <-> signal value), else quantity = value * scale.
// `raw` makes the signal value the raw integer instead of the DBC physical value.
struct FieldSpec {
  std::string signal;
  std::size_t signal_index = 0;  // into dbc::Message::signals
  int quantity = -1;             // CommandQuantity or ReportQuantity, -1 for a constant
  bool raw = false;
  double scale = 1.0;
  std::optional<double> constant;
  std::vector<std::pair<double, double>> table;  // (quantity, signal value), quantity ascending
  std::vector<std::pair<double, double>> inverse_table;  // (signal value, quantity), ascending
  // Enumerations: (quantity value, signal value); several signal values may map to one
  // quantity value (reports), the first one is what is encoded.
  std::vector<std::pair<int, std::int64_t>> map;
  std::optional<double> threshold;  // report booleans: signal value >= threshold
  bool invert = false;              // booleans: 1 - value
  FaultKind fault = FaultKind::kGeneric;
};

struct MessageSpec {
  std::string name;
  const dbc::Message* message = nullptr;  // into Profile::dbc
  std::int64_t cycle_ns = 0;
  std::string counter_signal;   // empty: none
  std::string checksum_scheme;  // empty: none
  std::string checksum_signal;
  std::uint64_t counter_modulus = 0;  // 0 without a counter
  std::vector<FieldSpec> fields;
  // Commands: two frames never closer than this (YAML min_interval_ms, default half the cycle:
  // zeusd never steps sooner than half a control period after the previous step).
  std::int64_t min_interval_ns = 0;
};

// When command frames go out. periodic: on the control tick only, for ECUs that check the
// cycle time (GM). on_command: also as soon as a fresh command arrives, so its frames reach the
// bus after the DDS hop instead of up to a period later (the ECU takes cyclic-and-on-event).
enum class TxTiming : std::uint8_t { kPeriodic, kOnCommand };

// What the car's own side (the simulated ECU) needs beyond the frames. The profile writes these
// among the safety limits; the daemon's loader validates them with the rest, this loader only
// reads them (type-checked). Defaults: ecu_defaults.hpp, the safety core's too.
struct EcuSettings {
  // limits.steer_ratio and limits.override_steer_torque_nm.
  double steer_ratio = kDefaultSteerRatio;
  double override_steer_torque_nm = kDefaultOverrideSteerTorqueNm;
  // hooks.steer_torque_from_angle.max_torque: the full torque of a torque-steered EPS (raw
  // actuator units), unset without the hook.
  std::optional<double> steer_torque_max;
};

struct Profile {
  std::string name;
  std::filesystem::path yaml_path;
  std::filesystem::path dbc_path;
  std::shared_ptr<const dbc::Database> dbc;  // integrity configured from the profile
  TxTiming tx_timing = TxTiming::kPeriodic;
  std::vector<MessageSpec> commands;  // the daemon's TX whitelist, in YAML order
  std::vector<MessageSpec> reports;   // the safety core's RX checks, in YAML order
  EcuSettings ecu;

  const MessageSpec* find_command(std::string_view message_name) const;
  const MessageSpec* find_report(std::string_view message_name) const;
  // Whether some command message carries `quantity` (a profile without a gear field cannot
  // shift by wire).
  bool commands_quantity(CommandQuantity quantity) const;
};

struct LoadOptions {
  // Use this DBC instead of the profile's `dbc:` (relative paths: to the working directory).
  std::optional<std::filesystem::path> dbc_override;
  // How the caller takes a DBC, for the error when a profile's DBC is supplied by the user
  // (`dbc_supplied_by_user:`) and none was given: the flag and the config key.
  std::string dbc_how = "give it with --dbc FILE";
};

// Loads and validates the car's side. The safety core's sections are left to the daemon's
// loader, which validates them strictly (only EcuSettings is read from them here). Errors read
// "file:line:col: key: problem (value)".
dbc::Result<Profile> load_profile(const std::filesystem::path& yaml_path,
                                  const LoadOptions& options = {});

// Where the profiles shipped with zeus live (daemon/profiles in the source tree), and the path
// of a shipped profile by name ("zeus_dbw" -> .../daemon/profiles/zeus_dbw.yaml).
std::filesystem::path shipped_profile_dir();
std::filesystem::path shipped_profile(std::string_view name);

}  // namespace zeus::vehicle
