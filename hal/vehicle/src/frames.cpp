#include "zeus/vehicle/frames.hpp"

#include <algorithm>

#include "zeus/dbc/integrity.hpp"
#include "zeus/vehicle/field.hpp"

namespace zeus::vehicle {

CommandFrameEncoder::CommandFrameEncoder(const Profile& profile) : profile_(&profile) {
  for (const auto& spec : profile.commands) templates_.push_back(template_frame(*spec.message));
}

dbc::CanFrame CommandFrameEncoder::encode(std::size_t command_index, const CommandValues& values,
                                          std::uint64_t counter) const {
  const auto& spec = profile_->commands[command_index];
  const auto& m = *spec.message;
  dbc::CanFrame frame = templates_[command_index];
  for (const auto& field : spec.fields) {
    const double q = field.quantity >= 0 ? values[static_cast<std::size_t>(field.quantity)] : 0.0;
    bool saturated = false;  // a reader of the frame sees it: the frame differs from the values
    write_field(m, field, q, frame, saturated);
  }
  if (!spec.counter_signal.empty() || !spec.checksum_scheme.empty()) {
    (void)dbc::apply_integrity(m, frame, counter);  // cannot fail: frame has the message length
  }
  return frame;
}

ReportFrameDecoder::ReportFrameDecoder(const Profile& profile)
    : profile_(&profile), index_(profile.reports) {
  std::size_t most = 0;
  for (const auto& spec : profile.reports) most = std::max(most, spec.fields.size());
  fields_.resize(most);
}

std::optional<ReportRx> ReportFrameDecoder::decode(const dbc::CanFrame& frame) {
  const auto found = index_.find(frame);
  if (!found) return std::nullopt;
  const auto& spec = profile_->reports[*found];
  const auto& m = *spec.message;
  ReportRx rx;
  rx.message = *found;
  field_count_ = 0;
  if (frame.len < m.length) {
    rx.length_ok = false;
    rx.checksum_ok = false;
    return rx;
  }
  rx.counter = dbc::counter_value(m, frame);
  rx.checksum_ok = spec.checksum_scheme.empty() || dbc::verify_checksum(m, frame);
  if (!rx.checksum_ok) return rx;  // a corrupted frame's values are never used
  for (std::size_t f = 0; f < spec.fields.size(); ++f) {
    const auto& field = spec.fields[f];
    const double value = read_field(m, field, frame);
    fields_[f] = value;
    values_[static_cast<std::size_t>(field.quantity)] = value;
  }
  field_count_ = spec.fields.size();
  return rx;
}

}  // namespace zeus::vehicle
