#pragma once
// The integrity of one received profile frame (length, counter, checksum), the same rule for the
// report decoder (the daemon's side) and the command decoder (the ECU's side).

#include <cstddef>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/dbc/integrity.hpp"
#include "zeus/vehicle/profile.hpp"

namespace zeus::vehicle {

// Rx has message, counter, checksum_ok and length_ok (ReportRx, CommandRx). A frame shorter than
// its DBC message has neither a counter nor a trustworthy checksum.
template <class Rx>
Rx check_frame(std::size_t message, const MessageSpec& spec, const dbc::CanFrame& frame) {
  const auto& m = *spec.message;
  Rx rx;
  rx.message = message;
  if (frame.len < m.length) {
    rx.length_ok = false;
    rx.checksum_ok = false;
    return rx;
  }
  rx.counter = dbc::counter_value(m, frame);
  rx.checksum_ok = spec.checksum_scheme.empty() || dbc::verify_checksum(m, frame);
  return rx;
}

}  // namespace zeus::vehicle
