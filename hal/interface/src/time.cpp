#include "zeus/interface/time.hpp"

namespace zeus::interface {

// builtin_interfaces/Time keeps nanosec in [0, 1e9) also for negative times.
Time to_time(std::int64_t stamp_ns) {
  std::int64_t sec = stamp_ns / 1'000'000'000;
  std::int64_t nsec = stamp_ns % 1'000'000'000;
  if (nsec < 0) {
    nsec += 1'000'000'000;
    --sec;
  }
  return Time{static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(nsec)};
}

std::int64_t to_ns(const Time& t) {
  return static_cast<std::int64_t>(t.sec) * 1'000'000'000 + static_cast<std::int64_t>(t.nanosec);
}

}  // namespace zeus::interface
