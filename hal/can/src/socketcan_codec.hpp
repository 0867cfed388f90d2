// CanFrame <-> struct canfd_frame / can_frame, the kernel's wire structs. Pure, host-testable.
#pragma once

#include <linux/can.h>

#include <cstddef>
#include <optional>

#include "zeus/dbc/can_frame.hpp"

namespace zeus::can::detail {

// Fills `out` and returns the number of bytes to write (CAN_MTU or CANFD_MTU).
std::size_t to_kernel(const dbc::CanFrame& frame, canfd_frame& out);

// Parses `size` bytes read from a raw socket; nullopt when the size is neither MTU.
std::optional<dbc::CanFrame> from_kernel(const canfd_frame& in, std::size_t size);

}  // namespace zeus::can::detail
