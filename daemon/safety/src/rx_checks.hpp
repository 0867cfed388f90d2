// Feedback RX checks, panda-style: every report message must arrive with the next rolling
// counter, a good checksum, and at least once per feedback_lag_periods of its cycle time.
#pragma once

#include "zeus/safety/core.hpp"

namespace zeus::safety::detail {

// One received frame: updates its track, sets faults and counters.
void check_rx_event(const Config& config, State& state, const RxEvent& event, TimeNs now_ns,
                    FaultSet& faults);

// Lag over all messages; returns true when every message has been seen at least once.
bool check_rx_lag(const Config& config, State& state, TimeNs now_ns, FaultSet& faults);

}  // namespace zeus::safety::detail
