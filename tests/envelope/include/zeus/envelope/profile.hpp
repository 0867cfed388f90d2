// What the checker reads from a vehicle profile YAML (format: docs/vehicle.md): the limits,
// and for each command and report message its counter, checksum and which signal carries
// which quantity. Read with yaml-cpp, independently of the product's loaders. Keys the checker
// does not need are ignored (the product's loader validates the file); a key it needs with a
// wrong type is an InputError naming file:line.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace zeus::envelope {

// The envelope; defaults are the safety core's (daemon/safety limits.hpp), for the keys a
// profile may leave out. tests/envelope/defaults_test.cpp keeps the two in step.
struct EnvelopeLimits {
  double wheelbase_m = 2.7;
  double steer_ratio = 15.0;
  double steer_angle_max_rad = 7.85;
  std::vector<std::pair<double, double>> steer_rate_table = {
      {0.0, 7.0}, {5.0, 4.0}, {15.0, 1.5}, {30.0, 0.6}};  // [speed m/s, rate rad/s]
  double lat_accel_max_mps2 = 3.0;
  double lat_jerk_max_mps3 = 5.0;
  double accel_max_mps2 = 2.0;
  double accel_min_mps2 = -3.5;
  double jerk_up_max_mps3 = 2.5;
  double jerk_down_max_mps3 = 5.0;
  double speed_max_mps = 30.0;
  double overspeed_decel_mps2 = 0.5;
  double brake_decel_max_mps2 = 4.0;
  double brake_rate_max_mps3 = 10.0;
  double standstill_speed_mps = 0.1;
  double brake_hold_decel_mps2 = 1.5;
  double safe_stop_jerk_mps3 = 2.5;

  // Max |steering rate| at |speed|: linear between the table's points, the ends held.
  double steer_rate_at(double speed_mps) const;
  double fastest_steer_rate() const;
};

// One `signal: quantity` entry of a command or report message.
struct FieldSpec {
  std::string signal;
  std::string quantity;            // empty for a constant
  std::optional<double> constant;  // `{value: x}`
  double scale = 1.0;              // quantity = signal value * scale
  bool raw = false;                // the signal value is the raw integer
  bool invert = false;
  std::optional<double> threshold;
  std::vector<std::pair<double, double>> table;           // [quantity, signal value]
  std::vector<std::pair<std::string, std::int64_t>> map;  // quantity name or number -> raw
  int line = 0;

  // Signal value (physical, or raw when `raw`) -> quantity; gear names come back as their
  // index in kGearNames.
  double to_quantity(double signal_value) const;
};

inline constexpr const char* kGearNames[] = {"none", "park", "reverse", "neutral", "drive"};

struct MessageSpec {
  std::string name;
  std::optional<double> cycle_ms;
  std::optional<double> min_interval_ms;
  std::string counter;
  std::string checksum_signal;
  std::string checksum_scheme;
  std::vector<FieldSpec> fields;
  int line = 0;

  const FieldSpec* field(const std::string& quantity) const;
};

// A torque-steered profile's torque limits (hooks.steer_torque_from_angle, docs/vehicle.md),
// in the torque signal's raw units; panda's GM torque rules.
struct TorqueLimits {
  double max_torque = 0.0;
  double max_rate_up = 0.0;    // per frame, moving away from zero
  double max_rate_down = 0.0;  // per frame, moving toward zero
  double driver_allowance = 0.0;
  double driver_factor = 0.0;
  double driver_torque_per_nm = 1.0;
};

struct EnvelopeProfile {
  std::filesystem::path yaml_path;
  std::filesystem::path dbc_path;  // resolved against the YAML's directory
  std::string name;
  double propulsion_min_mps2 = -10.0;  // longitudinal.propulsion_min_mps2 (the product's default)
  EnvelopeLimits limits;
  std::optional<TorqueLimits> torque;
  std::vector<MessageSpec> commands;
  std::vector<MessageSpec> reports;
};

EnvelopeProfile load_envelope_profile(const std::filesystem::path& yaml_path);

}  // namespace zeus::envelope
