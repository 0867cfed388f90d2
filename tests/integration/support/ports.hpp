// Free loopback ports for one test's simulated devices, so tests running in parallel (ctest -j)
// never share a sensor port.
#pragma once

#include <cstdint>

namespace zeus::itest {

// A port on 127.0.0.1 the kernel just handed out for `socket_type` (SOCK_STREAM or SOCK_DGRAM)
// and released again: free now, and unlikely to be handed out again soon.
std::uint16_t free_loopback_port(int socket_type);

}  // namespace zeus::itest
