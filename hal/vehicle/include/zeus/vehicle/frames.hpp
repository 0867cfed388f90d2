// The side of a profile that drives the car (zeusd, tools): command quantities -> command
// frames, report frames -> report quantities. The car's side is ecu.hpp; both use the same
// FieldSpecs, so the wire format is defined once and round-trips.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/vehicle/message_index.hpp"
#include "zeus/vehicle/profile.hpp"
#include "zeus/vehicle/quantity.hpp"

namespace zeus::vehicle {

class CommandFrameEncoder {
 public:
  explicit CommandFrameEncoder(const Profile& profile);  // profile must outlive the encoder

  // Command message i (index into Profile::commands) with every field from `values` (constants
  // as the profile states them), its rolling counter at `counter` and its checksum.
  dbc::CanFrame encode(std::size_t command_index, const CommandValues& values,
                       std::uint64_t counter) const;

 private:
  const Profile* profile_;
  std::vector<dbc::CanFrame> templates_;  // start values of every signal, per command message
};

struct ReportRx {
  std::size_t message = 0;  // index into Profile::reports
  std::optional<std::uint64_t> counter;
  bool checksum_ok = true;  // true when the message has no checksum
  bool length_ok = true;    // false: shorter than the DBC message, values not read
};

class ReportFrameDecoder {
 public:
  explicit ReportFrameDecoder(const Profile& profile);  // profile must outlive the decoder

  // A report frame: its counter and checksum; when both length and checksum are right, each
  // field's quantity goes into values() and field_values(). Other frames -> nullopt.
  std::optional<ReportRx> decode(const dbc::CanFrame& frame);
  const ReportValues& values() const { return values_; }
  // The quantities of the last frame read, one per field of its message (in MessageSpec::fields
  // order: several fault fields share one quantity, each keeps its own value here).
  std::span<const double> field_values() const { return {fields_.data(), field_count_}; }

 private:
  const Profile* profile_;
  MessageIndex index_;
  ReportValues values_{};
  std::vector<double> fields_;  // sized for the report message with the most fields
  std::size_t field_count_ = 0;
};

}  // namespace zeus::vehicle
