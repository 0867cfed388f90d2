#include "zeus/vehicle/ecu.hpp"

#include "zeus/dbc/integrity.hpp"
#include "zeus/vehicle/field.hpp"

namespace zeus::vehicle {

CommandFrameDecoder::CommandFrameDecoder(const Profile& profile)
    : profile_(&profile), index_(profile.commands), per_message_(profile.commands.size()) {}

bool CommandFrameDecoder::carries(std::size_t i, CommandQuantity q) const {
  for (const auto& field : profile_->commands[i].fields) {
    if (field.quantity == static_cast<int>(q)) return true;
  }
  return false;
}

std::optional<FrameRx> CommandFrameDecoder::decode(const dbc::CanFrame& frame) {
  const auto found = index_.find(frame);
  if (!found) return std::nullopt;
  const auto& spec = profile_->commands[*found];
  const auto& m = *spec.message;
  FrameRx rx;
  check_frame(*found, spec, frame, rx);
  if (!rx.checksum_ok) return rx;  // a corrupted frame's values are never used
  auto& mine = per_message_[*found];
  for (const auto& field : spec.fields) {
    if (field.quantity < 0) continue;  // constants carry nothing
    const double q = read_field(m, field, frame);
    mine[static_cast<std::size_t>(field.quantity)] = q;
    values_[static_cast<std::size_t>(field.quantity)] = q;
  }
  return rx;
}

ReportFrameEncoder::ReportFrameEncoder(const Profile& profile) : profile_(&profile) {
  for (const auto& spec : profile.reports) templates_.push_back(template_frame(*spec.message));
}

dbc::CanFrame ReportFrameEncoder::encode(std::size_t report_index, const ReportValues& values,
                                         std::uint32_t faults, std::uint64_t counter) const {
  const auto& spec = profile_->reports[report_index];
  const auto& m = *spec.message;
  dbc::CanFrame frame = templates_[report_index];
  for (const auto& field : spec.fields) {
    double q = values[static_cast<std::size_t>(field.quantity)];
    if (field.quantity == static_cast<int>(ReportQuantity::kFault)) {
      q = (faults >> static_cast<unsigned>(field.fault)) & 1U ? 1.0 : 0.0;
    }
    bool saturated = false;
    write_field(m, field, q, frame, saturated);
  }
  if (!spec.counter_signal.empty() || !spec.checksum_scheme.empty()) {
    (void)dbc::apply_integrity(m, frame, counter);
  }
  return frame;
}

}  // namespace zeus::vehicle
