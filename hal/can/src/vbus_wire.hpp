// The record one vbus node sends to another: a fixed 88-byte message, host byte order (vbus
// never leaves the machine). Versioned by the magic so a mismatched peer is rejected, not misread.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "zeus/dbc/can_frame.hpp"

namespace zeus::can::detail {

struct VbusWire {
  static constexpr std::uint32_t kMagic = 0x3142565AU;  // "ZVB1"
  static constexpr std::uint8_t kFd = 1, kBrs = 2, kEsi = 4, kRemote = 8, kExtended = 16,
                                kError = 32;
  std::uint32_t magic = kMagic;
  std::uint32_t id = 0;
  // CLOCK_REALTIME when the frame was put on the bus: the receive stamp, as on vcan where the
  // kernel stamps the looped-back frame at transmit time (same machine, same clock). A kernel
  // enqueue stamp would not do: frames queued before a new connection is accepted get none.
  std::int64_t sent_ns = 0;
  std::uint8_t flags = 0;
  std::uint8_t len = 0;
  std::array<std::uint8_t, 6> reserved{};
  std::array<std::uint8_t, dbc::CanFrame::kMaxFdLen> data{};
};
static_assert(sizeof(VbusWire) == 88);

VbusWire to_wire(const dbc::CanFrame& frame);
// nullopt when the record is not a valid frame (wrong size, magic, length).
std::optional<dbc::CanFrame> from_wire(const void* bytes, std::size_t size);

}  // namespace zeus::can::detail
