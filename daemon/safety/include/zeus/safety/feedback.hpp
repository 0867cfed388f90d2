// Feedback from the vehicle: decoded by daemon/vehicle, checked here.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "zeus/safety/types.hpp"

namespace zeus::safety {

// The decoded vehicle state (latest value of every report message). Pedals are 0..1.
struct VehicleReport {
  TimeNs stamp_ns = 0;
  double speed_mps = 0.0;  // signed (negative in reverse); limits use |speed|
  double steer_angle_rad = 0.0;
  double steer_rate_radps = 0.0;
  double driver_torque_nm = 0.0;
  std::array<double, 4> wheel_speed_mps{};  // FL, FR, RL, RR
  double accel_pedal = 0.0;
  double brake_pedal = 0.0;
  Gear gear = Gear::kNone;
  bool dbw_enabled = false;          // the ECU says it is following our commands
  bool dbw_fault = false;            // any ECU fault: -> FAULT
  std::uint32_t dbw_fault_bits = 0;  // profile-specific detail, reported only
  // Overrides flagged by the ECU itself (in addition to the thresholds in Limits).
  bool override_steer = false;
  bool override_accel = false;
  bool override_brake = false;
  // The profile maps all four wheel speeds (set by its decoder): wheel_speed_mps is a second
  // speed source, cross-checked against speed_mps and counted in the plausible speed.
  bool has_wheel_speeds = false;
};

// One feedback message the core watches: period from the DBC cycle time.
struct RxMessage {
  std::string name;                  // for diagnostics, e.g. "DBW_SteeringReport"
  TimeNs period_ns = 0;              // expected cycle time (> 0)
  std::uint32_t counter_modulo = 0;  // rolling counter wraps at this (16 for 4 bits); 0 = none
  bool has_checksum = false;
};
constexpr std::size_t kMaxRxMessages = 16;

// One received feedback frame, after decoding (index into Config::rx).
struct RxEvent {
  std::uint32_t message = 0;
  TimeNs stamp_ns = 0;        // receive time on the core's clock (a future stamp counts as now)
  std::uint32_t counter = 0;  // ignored when the message has no counter
  bool checksum_ok = true;    // ignored when the message has no checksum
};

}  // namespace zeus::safety
