#include "vbus_wire.hpp"

#include <algorithm>
#include <cstring>

namespace zeus::can::detail {

VbusWire to_wire(const dbc::CanFrame& frame) {
  VbusWire wire;
  wire.id = frame.id;
  wire.sent_ns = frame.stamp_ns;
  wire.len = frame.len;
  wire.flags = static_cast<std::uint8_t>(
      (frame.fd ? VbusWire::kFd : 0) | (frame.brs ? VbusWire::kBrs : 0) |
      (frame.esi ? VbusWire::kEsi : 0) | (frame.remote ? VbusWire::kRemote : 0) |
      (frame.extended ? VbusWire::kExtended : 0) | (frame.error ? VbusWire::kError : 0));
  std::copy_n(frame.data.begin(), std::min<std::size_t>(frame.len, wire.data.size()),
              wire.data.begin());
  return wire;
}

std::optional<dbc::CanFrame> from_wire(const void* bytes, std::size_t size) {
  if (size != sizeof(VbusWire)) return std::nullopt;
  VbusWire wire;
  std::memcpy(&wire, bytes, sizeof wire);
  if (wire.magic != VbusWire::kMagic || wire.len > dbc::CanFrame::kMaxFdLen) return std::nullopt;
  dbc::CanFrame frame;
  frame.id = wire.id;
  frame.stamp_ns = wire.sent_ns;
  frame.len = wire.len;
  frame.fd = (wire.flags & VbusWire::kFd) != 0;
  frame.brs = (wire.flags & VbusWire::kBrs) != 0;
  frame.esi = (wire.flags & VbusWire::kEsi) != 0;
  frame.remote = (wire.flags & VbusWire::kRemote) != 0;
  frame.extended = (wire.flags & VbusWire::kExtended) != 0;
  frame.error = (wire.flags & VbusWire::kError) != 0;
  if (!frame.fd && frame.len > dbc::CanFrame::kMaxClassicLen) return std::nullopt;
  std::copy_n(wire.data.begin(), frame.len, frame.data.begin());
  return frame;
}

}  // namespace zeus::can::detail
