// The by-wire ECU's side of a profile (used by the simulator and by tests): command frames ->
// command quantities, report quantities -> report frames. Same FieldSpecs as the side that
// drives the car (frames.hpp), so the wire format is defined once and round-trips.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/vehicle/frame_check.hpp"
#include "zeus/vehicle/message_index.hpp"
#include "zeus/vehicle/profile.hpp"
#include "zeus/vehicle/quantity.hpp"

namespace zeus::vehicle {

class CommandFrameDecoder {
 public:
  explicit CommandFrameDecoder(const Profile& profile);

  // A command frame: its quantities go into values() (only the fields that message carries)
  // and into message_values(i), with its counter and checksum (FrameRx::message indexes
  // Profile::commands); other frames -> nullopt.
  std::optional<FrameRx> decode(const dbc::CanFrame& frame);
  const CommandValues& values() const { return values_; }
  const CommandValues& message_values(std::size_t i) const { return per_message_[i]; }
  // Whether command message i carries quantity q.
  bool carries(std::size_t i, CommandQuantity q) const;

 private:
  const Profile* profile_;
  MessageIndex index_;
  CommandValues values_{};
  std::vector<CommandValues> per_message_;
};

class ReportFrameEncoder {
 public:
  explicit ReportFrameEncoder(const Profile& profile);

  // Report message i from the quantities; `faults` has bit (1 << FaultKind) set for each ECU
  // fault to raise (fault fields of other kinds stay 0).
  dbc::CanFrame encode(std::size_t report_index, const ReportValues& values, std::uint32_t faults,
                       std::uint64_t counter) const;

 private:
  const Profile* profile_;
  std::vector<dbc::CanFrame> templates_;
};

}  // namespace zeus::vehicle
