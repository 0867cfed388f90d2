// Both of zeusd's clocks, read back to back: CLOCK_MONOTONIC, which the safety core and every
// timer run on, and CLOCK_REALTIME, which CAN receive stamps and clients' command stamps are
// made on. Their difference at that moment carries a realtime stamp onto the monotonic clock.
#pragma once

#include <cstdint>

namespace zeus::daemon {

struct ClockPair {
  std::int64_t mono_ns = 0;
  std::int64_t real_ns = 0;
};

}  // namespace zeus::daemon
