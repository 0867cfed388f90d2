// The state machine as data: every legal edge is one row of kTransitions. Guards (why a legal
// edge may still be refused, e.g. arming without feedback) live in core.cpp, next to the checks.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "zeus/safety/command.hpp"
#include "zeus/safety/types.hpp"

namespace zeus::safety {

enum class Event : std::uint8_t {
  // Operator requests.
  kArm,
  kDisarm,
  kEngage,
  kDisengage,
  kReset,
  kEstop,
  // Detected by the core, in this priority order each step.
  kFaultDetected,   // RX check failed, ECU fault, TX violation, clock backwards
  kOverride,        // driver torque / brake pedal / accel pedal
  kCommandTimeout,  // last valid command older than Limits::command_timeout_ns
  kHealthSafeStop,  // a sensor with a safe-stop reaction is stale/dead
  kStopComplete,    // standstill, Park requested and reported
};
constexpr int kEventCount = 11;

struct Transition {
  Mode from;
  Event event;
  Mode to;
};

inline constexpr std::array kTransitions{
    Transition{Mode::kStandby, Event::kArm, Mode::kArmed},
    Transition{Mode::kStandby, Event::kEstop, Mode::kFault},
    Transition{Mode::kStandby, Event::kFaultDetected, Mode::kFault},

    Transition{Mode::kArmed, Event::kDisarm, Mode::kStandby},
    Transition{Mode::kArmed, Event::kEngage, Mode::kEngaged},
    Transition{Mode::kArmed, Event::kEstop, Mode::kFault},
    Transition{Mode::kArmed, Event::kFaultDetected, Mode::kFault},
    Transition{Mode::kArmed, Event::kOverride, Mode::kStandby},

    Transition{Mode::kEngaged, Event::kDisengage, Mode::kSafeStop},
    Transition{Mode::kEngaged, Event::kEstop, Mode::kSafeStop},
    Transition{Mode::kEngaged, Event::kFaultDetected, Mode::kFault},
    Transition{Mode::kEngaged, Event::kOverride, Mode::kStandby},
    Transition{Mode::kEngaged, Event::kCommandTimeout, Mode::kSafeStop},
    Transition{Mode::kEngaged, Event::kHealthSafeStop, Mode::kSafeStop},

    Transition{Mode::kSafeStop, Event::kEstop, Mode::kSafeStop},
    Transition{Mode::kSafeStop, Event::kFaultDetected, Mode::kFault},
    Transition{Mode::kSafeStop, Event::kOverride, Mode::kStandby},
    Transition{Mode::kSafeStop, Event::kStopComplete, Mode::kStandby},

    Transition{Mode::kFault, Event::kReset, Mode::kStandby},
};

// The target mode of `event` in `from`, or nullopt when the table has no such edge.
std::optional<Mode> next_mode(Mode from, Event event);

Event event_of(Request request);
const char* to_string(Event event);

}  // namespace zeus::safety
