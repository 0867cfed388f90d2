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

class ReportFrameDecoder {
 public:
  explicit ReportFrameDecoder(const Profile& profile);  // profile must outlive the decoder

  // A report frame: true, and `rx` says which report (index into Profile::reports), its counter
  // and checksum; when both length and checksum are right, each field's quantity goes into
  // values() and to on_field(report index, field index in MessageSpec::fields, FieldSpec,
  // quantity), in field order (several fault fields share one quantity: on_field sees each).
  // Other frames -> false. Inline and visitor-driven so that a caller mapping quantities onward
  // (the daemon's feedback decoder) reads each field once, with no copy.
  template <class OnField>
  bool decode(const dbc::CanFrame& frame, FrameRx& rx, OnField&& on_field) {
    const auto found = index_.find(frame);
    if (!found) return false;
    const auto& spec = profile_->reports[*found];
    check_frame(*found, spec, frame, rx);
    if (!rx.checksum_ok) return true;  // a corrupted frame's values are never used
    // The bounds held in locals: on_field writes memory the compiler cannot tell from them.
    const FieldSpec* const fields = spec.fields.data();
    const std::size_t count = spec.fields.size();
    const auto& message = *spec.message;
    for (std::size_t f = 0; f < count; ++f) {
      const auto& field = fields[f];
      const double value = read_field(message, field, frame);
      values_[static_cast<std::size_t>(field.quantity)] = value;
      on_field(*found, f, field, value);
    }
    return true;
  }
  const ReportValues& values() const { return values_; }

 private:
  const Profile* profile_;
  MessageIndex index_;
  ReportValues values_{};
};

}  // namespace zeus::vehicle
