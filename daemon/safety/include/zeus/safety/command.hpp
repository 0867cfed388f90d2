// What the active commander (autonomy over DDS, or zeusctl) sends, and operator requests.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "zeus/safety/types.hpp"

namespace zeus::safety {

// One control command. NaN/inf fields or an unknown gear reject the whole command (counted,
// reported in Outputs::rejected); finite out-of-envelope values are clamped, each clamp
// reported. A rejected command does not feed the watchdog.
struct Command {
  // When the daemon received it, on the core's clock (not the sender's clock: staleness is
  // about what reached us). Must not be in the future nor older than the last accepted one.
  TimeNs stamp_ns = 0;
  double steer_angle_rad = 0.0;   // see Limits::steer_ratio for the convention
  double accel_mps2 = 0.0;        // signed longitudinal target; the profile maps < 0 to brake
  double brake_decel_mps2 = 0.0;  // explicit friction-brake demand, >= 0 (standstill hold)
  Gear gear = Gear::kNone;        // kNone = no change
  std::uint64_t sequence = 0;     // sender's sequence number, reported back (not checked)
  // The lease (commander generation) it was authorised under: only a command of the lease in
  // force (Inputs::lease) counts as fresh, so one commander never drives on another's command.
  std::uint64_t lease = 0;
};

// Operator requests (zeusctl / DDS request topic). Each gets a reply in the same step.
// The values are the wire's (zeus_msgs.idl Request_Constants): 0 is none, so a zeroed sample
// never asks for anything.
enum class Request : std::uint8_t {
  kArm = 1,
  kDisarm,
  kEngage,
  kDisengage,  // ENGAGED -> SAFE_STOP: the car is brought to a stop, not dropped at speed
  kReset,      // FAULT -> STANDBY once the cause is gone
  kEstop,      // ENGAGED/SAFE_STOP -> SAFE_STOP; STANDBY/ARMED -> FAULT (blocks arming)
};
inline constexpr std::array kRequests{Request::kArm,       Request::kDisarm, Request::kEngage,
                                      Request::kDisengage, Request::kReset,  Request::kEstop};

// Why a request was refused; to_string() gives the sentence the CLI prints.
enum class Refusal : std::uint8_t {
  kNone,
  kNotAllowedInMode,      // the transition table has no such edge from the current mode
  kNoFeedback,            // a feedback message has never been received
  kFeedbackFault,         // an RX check is failing right now (lagging)
  kOverrideActive,        // the driver is still on the wheel or a pedal
  kEcuFault,              // the by-wire ECU reports a fault
  kHealth,                // a sensor with a safe-stop reaction is stale/dead
  kNoFreshCommand,        // engaging needs a command younger than the timeout
  kSteerOutsideEnvelope,  // measured steering beyond the angle / lateral-accel bound
  kOverspeed,             // measured speed above the speed cap
};

struct RequestReply {
  Request request = Request::kArm;
  bool accepted = false;
  Refusal reason = Refusal::kNone;
  Mode mode_after = Mode::kStandby;
};

// Which field made a command garbage.
enum class CommandField : std::uint8_t {
  kStamp,
  kSteerAngle,
  kAccel,
  kBrake,
  kGear,
};

struct CommandRejection {
  CommandField field = CommandField::kStamp;
  double value = 0.0;  // the offending value (stamp as double ns, gear as its number)
  std::uint64_t sequence = 0;
};

// The one name of each request (arm, disarm, ...: zeusctl's verbs, logs); parse_request takes
// exactly that name back.
const char* to_string(Request request);
std::optional<Request> parse_request(std::string_view name);
const char* to_string(Refusal reason);
const char* to_string(CommandField field);

}  // namespace zeus::safety
