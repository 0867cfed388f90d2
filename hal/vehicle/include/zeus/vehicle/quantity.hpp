// The vocabulary a profile maps DBC signals to: what each command field is computed from, and
// what each report field means. Names are what profile YAML files write.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace zeus::vehicle {

// What command signals carry. The daemon derives them from the safety core's actuation.
enum class CommandQuantity : std::uint8_t {
  kEnable,          // actuation.enable (heartbeat/enable bit)
  kSteerActive,     // actuation.enable
  kLongActive,      // actuation.enable
  kBrakeActive,     // actuation.enable
  kSteerAngle,      // steer_angle_rad (the angle the profile commands, see limits.steer_ratio)
  kSteerTorque,     // output of the steer_torque_from_angle hook (raw actuator units)
  kAccel,           // accel_mps2, signed total longitudinal target
  kPropulsion,      // max(accel_mps2, longitudinal.propulsion_min_mps2): powertrain share
  kBrakeDecel,      // friction-brake share (>= 0): max(brake_decel, propulsion_min - accel)
  kBrakeHold,       // actuation.brake_hold
  kStandstillHold,  // same as brake_hold, for "full stop" flags
  kBrakeState,      // 0 released, 1 braking, 2 holding at standstill (mapped by `map`)
  kGear,            // actuation.gear, numbered as Gear (mapped by `map`)
  kSteerRateLimit,  // the fastest rate of limits.steer_rate_table (the ECU's own guard)
};
constexpr int kCommandQuantityCount = 14;
// Every command quantity's value, indexed by CommandQuantity.
using CommandValues = std::array<double, kCommandQuantityCount>;

// What a report signal means. The daemon fills the safety core's vehicle report from these;
// the simulator fills them from its ground truth. Quantities the core does not use are kept for
// the simulator and tools (yaw rate, accelerations, ECU detail).
enum class ReportQuantity : std::uint8_t {
  kSpeed,         // m/s, signed
  kSteerAngle,    // rad (same convention as the command)
  kSteerRate,     // rad/s
  kDriverTorque,  // Nm at the steering wheel
  kWheelSpeedFL,
  kWheelSpeedFR,
  kWheelSpeedRL,
  kWheelSpeedRR,
  kAccelPedal,     // 0..1
  kBrakePedal,     // 0..1
  kGear,           // numbered as Gear, mapped by `map`
  kDbwEnabled,     // bool
  kOverrideSteer,  // bool, flagged by the ECU
  kOverrideAccel,
  kOverrideBrake,
  kFault,          // bool, any ECU fault (each such field is one bit of dbw_fault_bits)
  kLongAccel,      // m/s^2 measured (informational)
  kYawRate,        // rad/s (informational)
  kBrakePressure,  // bar (informational)
  kSteerEnabled,   // bool, steering actuator following (informational)
  kLongEnabled,
  kBrakeEnabled,
  kGearRejected,      // bool
  kGearRejectReason,  // 0 none, 1 not at standstill, 2 brake not held, 3 not enabled
  kEcuState,          // 0 standby, 1 enabled, 2 override, 3 fault
};
constexpr int kReportQuantityCount = 25;
// Every report quantity's value, indexed by ReportQuantity.
using ReportValues = std::array<double, kReportQuantityCount>;

std::string_view to_string(CommandQuantity q);
std::string_view to_string(ReportQuantity q);
std::optional<CommandQuantity> parse_command_quantity(std::string_view name);
std::optional<ReportQuantity> parse_report_quantity(std::string_view name);

}  // namespace zeus::vehicle
