#include "socketcan_codec.hpp"

#include <algorithm>
#include <cstring>

namespace zeus::can::detail {

std::size_t to_kernel(const dbc::CanFrame& frame, canfd_frame& out) {
  std::memset(&out, 0, sizeof out);
  out.can_id = frame.id;
  if (frame.error) {
    out.can_id = (frame.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  } else if (frame.extended) {
    out.can_id |= CAN_EFF_FLAG;
  }
  if (frame.remote) out.can_id |= CAN_RTR_FLAG;
  out.len = frame.len;
  std::copy_n(frame.data.begin(), frame.len, out.data);
  if (frame.fd) {
    out.flags = static_cast<std::uint8_t>(CANFD_FDF | (frame.brs ? CANFD_BRS : 0) |
                                          (frame.esi ? CANFD_ESI : 0));
    return CANFD_MTU;
  }
  return CAN_MTU;
}

std::optional<dbc::CanFrame> from_kernel(const canfd_frame& in, std::size_t size) {
  if (size != CAN_MTU && size != CANFD_MTU) return std::nullopt;
  dbc::CanFrame frame;
  frame.fd = size == CANFD_MTU;
  frame.error = (in.can_id & CAN_ERR_FLAG) != 0;
  frame.extended = !frame.error && (in.can_id & CAN_EFF_FLAG) != 0;
  frame.remote = !frame.error && (in.can_id & CAN_RTR_FLAG) != 0;
  if (frame.error) {
    frame.id = in.can_id & CAN_ERR_MASK;
  } else {
    frame.id = in.can_id & (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  }
  const std::size_t max_len = frame.fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
  frame.len = static_cast<std::uint8_t>(std::min<std::size_t>(in.len, max_len));
  if (frame.fd) {
    frame.brs = (in.flags & CANFD_BRS) != 0;
    frame.esi = (in.flags & CANFD_ESI) != 0;
  }
  std::copy_n(in.data, frame.len, frame.data.begin());
  return frame;
}

}  // namespace zeus::can::detail
