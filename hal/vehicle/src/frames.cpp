#include "zeus/vehicle/frames.hpp"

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
    : profile_(&profile), index_(profile.reports) {}

}  // namespace zeus::vehicle
