// Names for every enum, for logs, the status topic and the CLI.
#include "zeus/safety/command.hpp"
#include "zeus/safety/diagnostics.hpp"
#include "zeus/safety/limits.hpp"
#include "zeus/safety/transitions.hpp"
#include "zeus/safety/types.hpp"

namespace zeus::safety {

namespace {
// The value whose to_string() is `name`: every parse below reads back the one name table.
template <class E, std::size_t N>
std::optional<E> by_name(const std::array<E, N>& values, std::string_view name) {
  for (const E value : values) {
    if (name == to_string(value)) return value;
  }
  return std::nullopt;
}
}  // namespace

const char* to_string(Mode mode) {
  switch (mode) {
    case Mode::kStandby:
      return "STANDBY";
    case Mode::kArmed:
      return "ARMED";
    case Mode::kEngaged:
      return "ENGAGED";
    case Mode::kSafeStop:
      return "SAFE_STOP";
    case Mode::kFault:
      return "FAULT";
  }
  return "?";
}

std::optional<Mode> parse_mode(std::string_view name) {
  return by_name(kModes, name);
}

const char* to_string(BusHealth health) {
  switch (health) {
    case BusHealth::kOk:
      return "ok";
    case BusHealth::kWarning:
      return "warning";
    case BusHealth::kPassive:
      return "error_passive";
    case BusHealth::kBusOff:
      return "bus_off";
  }
  return "?";
}

const char* to_string(HealthReaction reaction) {
  switch (reaction) {
    case HealthReaction::kIgnore:
      return "ignore";
    case HealthReaction::kWarn:
      return "warn";
    case HealthReaction::kSlow:
      return "slow";
    case HealthReaction::kSafeStop:
      return "safe_stop";
  }
  return "?";
}

std::optional<HealthReaction> parse_health_reaction(std::string_view text) {
  return by_name(std::array{HealthReaction::kIgnore, HealthReaction::kWarn, HealthReaction::kSlow,
                            HealthReaction::kSafeStop},
                 text);
}

const char* to_string(Request request) {
  switch (request) {
    case Request::kArm:
      return "arm";
    case Request::kDisarm:
      return "disarm";
    case Request::kEngage:
      return "engage";
    case Request::kDisengage:
      return "disengage";
    case Request::kReset:
      return "reset";
    case Request::kEstop:
      return "estop";
  }
  return "?";
}

std::optional<Request> parse_request(std::string_view name) {
  return by_name(kRequests, name);
}

const char* to_string(Refusal reason) {
  switch (reason) {
    case Refusal::kNone:
      return "accepted";
    case Refusal::kNotAllowedInMode:
      return "not allowed in the current mode";
    case Refusal::kNoFeedback:
      return "no vehicle feedback received yet on every report message";
    case Refusal::kFeedbackFault:
      return "a feedback check is failing (message lagging or bad)";
    case Refusal::kOverrideActive:
      return "driver override active (wheel torque or a pedal)";
    case Refusal::kEcuFault:
      return "the by-wire ECU reports a fault";
    case Refusal::kHealth:
      return "a sensor with a safe-stop reaction is stale or dead";
    case Refusal::kNoFreshCommand:
      return "no command received within the command timeout";
    case Refusal::kSteerOutsideEnvelope:
      return "measured steering is outside the angle/lateral-acceleration envelope";
    case Refusal::kOverspeed:
      return "vehicle speed above the speed cap";
  }
  return "?";
}

const char* to_string(CommandField field) {
  switch (field) {
    case CommandField::kStamp:
      return "stamp_ns";
    case CommandField::kSteerAngle:
      return "steer_angle_rad";
    case CommandField::kAccel:
      return "accel_mps2";
    case CommandField::kBrake:
      return "brake_decel_mps2";
    case CommandField::kGear:
      return "gear";
  }
  return "?";
}

const char* to_string(Fault fault) {
  switch (fault) {
    case Fault::kRxCounter:
      return "rx_counter";
    case Fault::kRxChecksum:
      return "rx_checksum";
    case Fault::kRxLag:
      return "rx_lag";
    case Fault::kRxUnknown:
      return "rx_unknown_message";
    case Fault::kEcuFault:
      return "ecu_fault";
    case Fault::kTxNotWhitelisted:
      return "tx_not_whitelisted";
    case Fault::kTxOverflow:
      return "tx_overflow";
    case Fault::kClockBackwards:
      return "clock_backwards";
    case Fault::kEstop:
      return "estop";
    case Fault::kForeignSender:
      return "foreign_sender";
    case Fault::kBusError:
      return "bus_error";
    case Fault::kEcuEnableMismatch:
      return "ecu_enable_mismatch";
    case Fault::kSpeedMismatch:
      return "speed_mismatch";
    case Fault::kTxRate:
      return "tx_rate";
    case Fault::kTxMismatch:
      return "tx_mismatch";
  }
  return "?";
}

const char* to_string(Bound bound) {
  switch (bound) {
    case Bound::kSteerAngle:
      return "steer_angle_max_rad";
    case Bound::kLatAccel:
      return "lat_accel_max_mps2";
    case Bound::kSteerRate:
      return "steer_rate_table";
    case Bound::kLatJerk:
      return "lat_jerk_max_mps3";
    case Bound::kAccelMax:
      return "accel_max_mps2";
    case Bound::kAccelMin:
      return "accel_min_mps2";
    case Bound::kSpeedCap:
      return "speed_cap";
    case Bound::kJerkUp:
      return "jerk_up_max_mps3";
    case Bound::kJerkDown:
      return "jerk_down_max_mps3";
    case Bound::kBrakeMax:
      return "brake_decel_max_mps2";
    case Bound::kBrakeMin:
      return "brake_decel_min (0)";
    case Bound::kBrakeRate:
      return "brake_rate_max_mps3";
    case Bound::kGearNotAllowed:
      return "gear_change_needs_standstill_and_brake";
  }
  return "?";
}

const char* to_string(Event event) {
  switch (event) {
    case Event::kArm:
      return "arm";
    case Event::kDisarm:
      return "disarm";
    case Event::kEngage:
      return "engage";
    case Event::kDisengage:
      return "disengage";
    case Event::kReset:
      return "reset";
    case Event::kEstop:
      return "estop";
    case Event::kFaultDetected:
      return "fault_detected";
    case Event::kOverride:
      return "driver_override";
    case Event::kCommandTimeout:
      return "command_timeout";
    case Event::kHealthSafeStop:
      return "health_safe_stop";
    case Event::kStopComplete:
      return "stop_complete";
  }
  return "?";
}

}  // namespace zeus::safety
