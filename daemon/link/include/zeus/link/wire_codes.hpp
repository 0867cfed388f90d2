// The safety core's vocabulary on the wire: modes, requests and gears. The IDL carries each enum
// as a uint8 whose named constants (zeus_msgs.idl) are the enum's own values, so converting is a
// cast, checked here once at compile time for every value; a code read off the wire is a value
// only if it is one of the enum's. Used by both ends of the link: zeusd and the client library.
#pragma once

#include <cstdint>
#include <optional>

#include "zeus/interface/messages.hpp"
#include "zeus/safety/command.hpp"
#include "zeus/safety/types.hpp"
#include "zeus/vehicle/gear.hpp"

namespace zeus::link {

namespace detail {
template <class E>
constexpr bool is_code(E value, std::uint8_t code) {
  return static_cast<std::uint8_t>(value) == code;
}
}  // namespace detail

static_assert(detail::is_code(safety::Mode::kStandby, zeus_msgs_msg_Mode_Constants_STANDBY));
static_assert(detail::is_code(safety::Mode::kArmed, zeus_msgs_msg_Mode_Constants_ARMED));
static_assert(detail::is_code(safety::Mode::kEngaged, zeus_msgs_msg_Mode_Constants_ENGAGED));
static_assert(detail::is_code(safety::Mode::kSafeStop, zeus_msgs_msg_Mode_Constants_SAFE_STOP));
static_assert(detail::is_code(safety::Mode::kFault, zeus_msgs_msg_Mode_Constants_FAULT));
static_assert(safety::kModes.size() == 5, "a new mode needs its Mode_Constants code");

static_assert(detail::is_code(safety::Request::kArm, zeus_msgs_msg_Request_Constants_ARM));
static_assert(detail::is_code(safety::Request::kDisarm, zeus_msgs_msg_Request_Constants_DISARM));
static_assert(detail::is_code(safety::Request::kEngage, zeus_msgs_msg_Request_Constants_ENGAGE));
static_assert(detail::is_code(safety::Request::kDisengage,
                              zeus_msgs_msg_Request_Constants_DISENGAGE));
static_assert(detail::is_code(safety::Request::kReset, zeus_msgs_msg_Request_Constants_RESET));
static_assert(detail::is_code(safety::Request::kEstop, zeus_msgs_msg_Request_Constants_ESTOP));
static_assert(safety::kRequests.size() == 6, "a new request needs its Request_Constants code");

static_assert(detail::is_code(vehicle::Gear::kNone, zeus_msgs_msg_Gear_Constants_UNKNOWN));
static_assert(detail::is_code(vehicle::Gear::kPark, zeus_msgs_msg_Gear_Constants_PARK));
static_assert(detail::is_code(vehicle::Gear::kReverse, zeus_msgs_msg_Gear_Constants_REVERSE));
static_assert(detail::is_code(vehicle::Gear::kNeutral, zeus_msgs_msg_Gear_Constants_NEUTRAL));
static_assert(detail::is_code(vehicle::Gear::kDrive, zeus_msgs_msg_Gear_Constants_DRIVE));
static_assert(vehicle::kGearNames.size() == 5, "a new gear needs its Gear_Constants code");
// Command.gear's "keep the current gear" is no gear's code.
static_assert(zeus_msgs_msg_Command_Constants_GEAR_UNCHANGED >= vehicle::kGearCount);

constexpr std::uint8_t to_wire(safety::Mode mode) {
  return static_cast<std::uint8_t>(mode);
}
constexpr std::uint8_t to_wire(safety::Request request) {
  return static_cast<std::uint8_t>(request);
}
constexpr std::uint8_t to_wire(vehicle::Gear gear) {
  return static_cast<std::uint8_t>(gear);
}

constexpr std::optional<safety::Mode> mode_from_wire(std::uint8_t code) {
  for (const auto mode : safety::kModes) {
    if (to_wire(mode) == code) return mode;
  }
  return std::nullopt;
}
constexpr std::optional<safety::Request> request_from_wire(std::uint8_t code) {
  for (const auto request : safety::kRequests) {
    if (to_wire(request) == code) return request;
  }
  return std::nullopt;
}
// Gear_Constants only (UNKNOWN is kNone); Command.gear's GEAR_UNCHANGED is the caller's to read.
constexpr std::optional<vehicle::Gear> gear_from_wire(std::uint8_t code) {
  for (const auto& name : vehicle::kGearNames) {
    if (to_wire(name.gear) == code) return name.gear;
  }
  return std::nullopt;
}

}  // namespace zeus::link
