// The time the safety core ages a command by, on its monotonic clock. Pure (every clock reading
// is passed in), so each rule below is unit-tested at its boundary.
//
// The link stamps a command when it takes the sample (its clock is CLOCK_MONOTONIC, like the
// core's); the client stamped it when it made it, on its own CLOCK_REALTIME. The earlier of the
// two counts — time in transit counts against the command, the safer reading — with the
// client's stamp carried onto the monotonic clock by the offset between zeusd's two clocks now.
// Then two clamps, in this order:
//  - never before the previous command's stamp: the core requires commands in order, and a
//    client clock behind ours (or our realtime clock stepped forward) would date it earlier;
//  - never after the step's own time (the `now` the core is given): a command that arrived
//    while the step drained the bus is newer than the step, and the core would reject it as
//    from the future.
#pragma once

#include <cstdint>

#include "zeus/daemon/clock_pair.hpp"

namespace zeus::daemon {

struct CommandStampInputs {
  std::int64_t received_mono_ns = 0;      // when the link took the sample
  std::int64_t sender_stamp_wall_ns = 0;  // the client's stamp (its CLOCK_REALTIME)
  ClockPair now;                          // zeusd's clocks, read as the step takes the command
  std::int64_t previous_stamp_ns = 0;     // what this returned for the previous command (0: none)
  std::int64_t step_ns = 0;               // the time the core is given for this step
};

std::int64_t command_stamp_mono(const CommandStampInputs& in);

}  // namespace zeus::daemon
