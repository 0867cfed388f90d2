// The side of a profile that drives the car (zeusd, tools): command quantities -> command
// frames, report frames -> report quantities. The car's side is ecu.hpp; both use the same
// FieldSpecs, so the wire format is defined once and round-trips.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/vehicle/field.hpp"
#include "zeus/vehicle/frame_check.hpp"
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
  // field's quantity goes into values() and to on_field(report index, field index in
  // MessageSpec::fields, FieldSpec, quantity), in field order (several fault fields share one
  // quantity: on_field sees each). Other frames -> nullopt. Inline and visitor-driven so that a
  // caller mapping quantities onward (the daemon's feedback decoder) reads each field once, with no
  // copy.
  template <class OnField>
  std::optional<ReportRx> decode(const dbc::CanFrame& frame, OnField&& on_field) {
    auto rx = check(frame);
    if (!rx || !rx->checksum_ok) return rx;  // a corrupted frame's values are never used
    const auto& spec = profile_->reports[rx->message];
    for (std::size_t f = 0; f < spec.fields.size(); ++f) {
      const auto& field = spec.fields[f];
      const double value = read_field(*spec.message, field, frame);
      values_[static_cast<std::size_t>(field.quantity)] = value;
      on_field(rx->message, f, field, value);
    }
    return rx;
  }
  const ReportValues& values() const { return values_; }

 private:
  // Which report, its length, counter and checksum (checksum_ok false when length is short).
  std::optional<ReportRx> check(const dbc::CanFrame& frame) const {
    const auto found = index_.find(frame);
    if (!found) return std::nullopt;
    return check_frame<ReportRx>(*found, profile_->reports[*found], frame);
  }

  const Profile* profile_;
  MessageIndex index_;
  ReportValues values_{};
};

}  // namespace zeus::vehicle
