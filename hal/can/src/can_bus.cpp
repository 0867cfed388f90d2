#include "zeus/can/can_bus.hpp"

#include <fmt/format.h>

namespace zeus::can {

std::uint32_t filter_word(const CanFrame& frame) {
  std::uint32_t word = frame.id;
  if (frame.extended) word |= kEffFlag;
  if (frame.remote) word |= kRtrFlag;
  return word;
}

bool CanFilter::matches(const CanFrame& frame) const {
  const bool equal = (filter_word(frame) & mask) == (id & mask);
  return invert ? !equal : equal;
}

bool passes(std::span<const CanFilter> filters, const CanFrame& frame) {
  for (const auto& filter : filters) {
    if (filter.matches(frame)) return true;
  }
  return false;
}

const char* to_string(BusState state) {
  switch (state) {
    case BusState::kErrorActive:
      return "error-active";
    case BusState::kErrorWarning:
      return "error-warning";
    case BusState::kErrorPassive:
      return "error-passive";
    case BusState::kBusOff:
      return "bus-off";
  }
  return "?";
}

const char* to_string(SendResult result) {
  switch (result) {
    case SendResult::kSent:
      return "sent";
    case SendResult::kQueued:
      return "queued";
    case SendResult::kDropped:
      return "dropped";
    case SendResult::kInvalid:
      return "invalid";
    case SendResult::kError:
      return "error";
  }
  return "?";
}

std::string validate_frame(const CanFrame& frame, bool fd_capable) {
  if (frame.error) {
    if (frame.id > 0x1FFFFFFFU)
      return fmt::format("error frame class 0x{:X} out of range", frame.id);
    if (frame.fd || frame.len != CanFrame::kMaxClassicLen) {
      return fmt::format("error frame must be classic with len 8, got len {}", frame.len);
    }
    return {};
  }
  const std::uint32_t max_id = frame.extended ? CanFrame::kMaxExtendedId : CanFrame::kMaxStandardId;
  if (frame.id > max_id) {
    return fmt::format("id 0x{:X} exceeds the {}-bit range (max 0x{:X})", frame.id,
                       frame.extended ? 29 : 11, max_id);
  }
  if (frame.fd) {
    if (!fd_capable) return "CAN FD frame on a classic CAN bus (interface MTU is not 72)";
    if (frame.remote) return "CAN FD has no remote frames";
    if (!dbc::is_valid_fd_len(frame.len)) {
      return fmt::format("len {} is not a CAN FD length (0-8,12,16,20,24,32,48,64)", frame.len);
    }
    return {};
  }
  if (frame.brs || frame.esi) return "brs/esi flags set on a classic frame";
  if (frame.len > CanFrame::kMaxClassicLen) {
    return fmt::format("len {} exceeds 8 on a classic frame (set fd for up to 64)", frame.len);
  }
  return {};
}

}  // namespace zeus::can
