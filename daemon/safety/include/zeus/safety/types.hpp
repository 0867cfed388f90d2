// Basic vocabulary of the safety core: time, modes, gears.
#pragma once

#include <cstdint>

#include "zeus/vehicle/gear.hpp"

namespace zeus::safety {

// Monotonic time in nanoseconds, on the daemon's clock. Every stamp the core sees (commands,
// feedback events, `now`) must be on this one clock; the core never reads a clock itself.
using TimeNs = std::int64_t;

constexpr TimeNs kMillisecond = 1'000'000;
constexpr TimeNs kSecond = 1'000'000'000;

// The safety state machine (transition table in transitions.hpp, drawn in docs/safety.md).
enum class Mode : std::uint8_t {
  kStandby,   // manual driving: nothing actuated, enable bit off
  kArmed,     // checks pass and run; nothing actuated yet; waiting for `engage`
  kEngaged,   // the active commander's commands are applied through the envelope
  kSafeStop,  // ramp to standstill, hold the brake, then request Park
  kFault,     // nothing actuated; latched until an operator `reset`
};
constexpr int kModeCount = 5;

// The gear vocabulary is the car's (zeus/vehicle/gear.hpp): one numbering for frames and core.
using Gear = vehicle::Gear;
using vehicle::kGearCount;

// The CAN controller's state as the bus reports it (error-passive or bus-off faults).
enum class BusHealth : std::uint8_t { kOk, kWarning, kPassive, kBusOff };
constexpr int kBusHealthCount = 4;

const char* to_string(Mode mode);
const char* to_string(Gear gear);
const char* to_string(BusHealth health);

}  // namespace zeus::safety
