// The two clocks the stack reads, in nanoseconds. Monotonic (CLOCK_MONOTONIC, what
// std::chrono::steady_clock reads on Linux) for deadlines, ages and health: it never jumps.
// Realtime (CLOCK_REALTIME) for stamps that leave the process and are compared with another
// host's clock (DDS stamps, candump logs). Pure rules take the time as an input instead.
#pragma once

#include <time.h>

#include <cstdint>

namespace zeus::hal {

namespace detail {
inline std::int64_t read_clock_ns(clockid_t clock) {
  timespec ts{};
  ::clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace detail

inline std::int64_t monotonic_ns() {
  return detail::read_clock_ns(CLOCK_MONOTONIC);
}

inline std::int64_t realtime_ns() {
  return detail::read_clock_ns(CLOCK_REALTIME);
}

}  // namespace zeus::hal
