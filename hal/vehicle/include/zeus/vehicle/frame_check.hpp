#pragma once
// The integrity of one received profile frame (length, counter, checksum), the same rule for the
// report decoder (the daemon's side) and the command decoder (the ECU's side).

#include <cstddef>
#include <cstdint>
#include <optional>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/dbc/integrity.hpp"
#include "zeus/vehicle/profile.hpp"

namespace zeus::vehicle {

// What a decoder learnt of a received report or command frame.
struct FrameRx {
  std::size_t message = 0;  // index into Profile::reports or Profile::commands
  std::optional<std::uint64_t> counter;
  bool checksum_ok = true;  // true when the message has no checksum
  bool length_ok = true;    // false: shorter than the DBC message, values not read
};

// Fills `rx` for `frame`, one of `spec` (message `message`). A frame shorter than its DBC message
// has neither a counter nor a trustworthy checksum. Filled in place, member by member: the feedback
// path runs it per frame, and a returned FrameRx (optional inside optional) is rebuilt through
// the stack with narrow stores read back by wide loads, which the CPU cannot forward.
inline void check_frame(std::size_t message, const MessageSpec& spec, const dbc::CanFrame& frame,
                        FrameRx& rx) {
  const auto& m = *spec.message;
  rx.message = message;
  if (frame.len < m.length) {
    rx.counter.reset();
    rx.length_ok = false;
    rx.checksum_ok = false;
    return;
  }
  rx.counter = dbc::counter_value(m, frame);
  rx.length_ok = true;
  rx.checksum_ok = spec.checksum_scheme.empty() || dbc::verify_checksum(m, frame);
}

}  // namespace zeus::vehicle
