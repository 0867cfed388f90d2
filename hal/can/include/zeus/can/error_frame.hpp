// SocketCAN error frames (linux/can/error.h) -> bus state and a readable description.
// Pure functions: the socketcan and vbus backends feed every error frame through them, and the
// vehicle simulator builds error frames with make_*() for fault injection.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "zeus/can/can_bus.hpp"

namespace zeus::can {

struct ErrorFrameInfo {
  std::optional<BusState> new_state;           // set when the frame reports a state change
  std::optional<std::uint8_t> tx_error_count;  // TEC/REC, when the frame carries them
  std::optional<std::uint8_t> rx_error_count;
  std::string description;  // e.g. "controller: tx error-passive; tec=130 rec=0"
};

// Decodes an error frame (frame.error must be set; id holds the CAN_ERR_* class bits).
ErrorFrameInfo decode_error_frame(const CanFrame& frame);

// State after `frame`: the reported state if any, else derived from the error counters
// (>=128 passive, >=96 warning), else unchanged.
BusState next_bus_state(BusState current, const CanFrame& frame);

// Error frames as a controller driver would emit them (for simulators and tests).
CanFrame make_state_error_frame(BusState state, std::uint8_t tx_errors, std::uint8_t rx_errors);
CanFrame make_restarted_error_frame();
// A protocol error (a bit or form error seen by the controller) that carries neither a state
// change nor the error counters: the frames a noisy but still error-active bus produces.
CanFrame make_protocol_error_frame();

}  // namespace zeus::can
