// Stamps on the link are wall-clock nanoseconds (CLOCK_REALTIME, read with
// zeus::hal::realtime_ns()): the daemon compares a command's stamp with its own clock, possibly
// across two time-synchronised hosts.
#pragma once

#include <cstdint>

#include "zeus/interface/messages.hpp"

namespace zeus::interface {

Time to_time(std::int64_t stamp_ns);
std::int64_t to_ns(const Time& t);

}  // namespace zeus::interface
