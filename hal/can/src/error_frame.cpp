#include "zeus/can/error_frame.hpp"

#include <fmt/format.h>
#include <linux/can/error.h>

namespace zeus::can {
namespace {

// Derives the state from TEC/REC the way a controller does (ISO 11898-1 fault confinement).
BusState state_from_counts(std::uint8_t tec, std::uint8_t rec) {
  const unsigned worst = tec > rec ? tec : rec;
  if (worst >= CAN_ERROR_PASSIVE_THRESHOLD) return BusState::kErrorPassive;
  if (worst >= CAN_ERROR_WARNING_THRESHOLD) return BusState::kErrorWarning;
  return BusState::kErrorActive;
}

void append(std::string& text, std::string_view part) {
  if (!text.empty()) text += "; ";
  text += part;
}

std::string controller_text(std::uint8_t bits) {
  std::string text;
  if (bits & CAN_ERR_CRTL_RX_OVERFLOW) append(text, "rx overflow");
  if (bits & CAN_ERR_CRTL_TX_OVERFLOW) append(text, "tx overflow");
  if (bits & CAN_ERR_CRTL_RX_WARNING) append(text, "rx error-warning");
  if (bits & CAN_ERR_CRTL_TX_WARNING) append(text, "tx error-warning");
  if (bits & CAN_ERR_CRTL_RX_PASSIVE) append(text, "rx error-passive");
  if (bits & CAN_ERR_CRTL_TX_PASSIVE) append(text, "tx error-passive");
  if (bits & CAN_ERR_CRTL_ACTIVE) append(text, "back to error-active");
  return text.empty() ? "unspecified" : text;
}

}  // namespace

ErrorFrameInfo decode_error_frame(const CanFrame& frame) {
  ErrorFrameInfo info;
  const std::uint32_t cls = frame.id;
  const auto byte = [&](std::size_t i) -> std::uint8_t {
    return i < frame.len ? frame.data[i] : 0;
  };
  if (cls & CAN_ERR_TX_TIMEOUT) append(info.description, "tx timeout");
  if (cls & CAN_ERR_LOSTARB)
    append(info.description, fmt::format("lost arbitration at bit {}", byte(0)));
  if (cls & CAN_ERR_CRTL) {
    const std::uint8_t bits = byte(1);
    append(info.description, "controller: " + controller_text(bits));
    if (bits & CAN_ERR_CRTL_ACTIVE) {
      info.new_state = BusState::kErrorActive;
    } else if (bits & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
      info.new_state = BusState::kErrorPassive;
    } else if (bits & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
      info.new_state = BusState::kErrorWarning;
    }
  }
  if (cls & CAN_ERR_PROT) {
    append(info.description,
           fmt::format("protocol violation type 0x{:02X} at 0x{:02X}", byte(2), byte(3)));
  }
  if (cls & CAN_ERR_TRX) append(info.description, fmt::format("transceiver 0x{:02X}", byte(4)));
  if (cls & CAN_ERR_ACK) append(info.description, "no ACK");
  if (cls & CAN_ERR_BUSERROR) append(info.description, "bus error");
  if (cls & CAN_ERR_CNT) {
    info.tx_error_count = byte(6);
    info.rx_error_count = byte(7);
    append(info.description, fmt::format("tec={} rec={}", byte(6), byte(7)));
  }
  // Bus-off and restart are the strongest statements and win over the controller bits.
  if (cls & CAN_ERR_RESTARTED) {
    append(info.description, "controller restarted");
    info.new_state = BusState::kErrorActive;
  }
  if (cls & CAN_ERR_BUSOFF) {
    append(info.description, "bus-off");
    info.new_state = BusState::kBusOff;
  }
  if (info.description.empty()) info.description = fmt::format("error class 0x{:X}", cls);
  return info;
}

BusState next_bus_state(BusState current, const CanFrame& frame) {
  const ErrorFrameInfo info = decode_error_frame(frame);
  if (info.new_state) return *info.new_state;
  if (info.tx_error_count && current != BusState::kBusOff) {
    return state_from_counts(*info.tx_error_count, *info.rx_error_count);
  }
  return current;
}

CanFrame make_state_error_frame(BusState state, std::uint8_t tx_errors, std::uint8_t rx_errors) {
  CanFrame frame;
  frame.error = true;
  frame.len = CAN_ERR_DLC;
  frame.id = CAN_ERR_CNT;
  frame.data[6] = tx_errors;
  frame.data[7] = rx_errors;
  switch (state) {
    case BusState::kBusOff:
      frame.id |= CAN_ERR_BUSOFF;
      break;
    case BusState::kErrorPassive:
      frame.id |= CAN_ERR_CRTL;
      frame.data[1] = tx_errors >= rx_errors ? CAN_ERR_CRTL_TX_PASSIVE : CAN_ERR_CRTL_RX_PASSIVE;
      break;
    case BusState::kErrorWarning:
      frame.id |= CAN_ERR_CRTL;
      frame.data[1] = tx_errors >= rx_errors ? CAN_ERR_CRTL_TX_WARNING : CAN_ERR_CRTL_RX_WARNING;
      break;
    case BusState::kErrorActive:
      frame.id |= CAN_ERR_CRTL;
      frame.data[1] = CAN_ERR_CRTL_ACTIVE;
      break;
  }
  return frame;
}

CanFrame make_restarted_error_frame() {
  CanFrame frame;
  frame.error = true;
  frame.len = CAN_ERR_DLC;
  frame.id = CAN_ERR_RESTARTED;
  return frame;
}

CanFrame make_protocol_error_frame() {
  CanFrame frame;
  frame.error = true;
  frame.len = CAN_ERR_DLC;
  frame.id = CAN_ERR_PROT | CAN_ERR_BUSERROR;
  frame.data[2] = CAN_ERR_PROT_BIT;
  return frame;
}

}  // namespace zeus::can
