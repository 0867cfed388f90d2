#include "zeus/vehicle/encoder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "zeus/dbc/codec.hpp"
#include "zeus/dbc/integrity.hpp"
#include "zeus/vehicle/field.hpp"

namespace zeus::vehicle {
safety::TxQuantity tx_quantity(CommandQuantity q) {
  using safety::TxQuantity;
  switch (q) {
    case CommandQuantity::kEnable:
    case CommandQuantity::kSteerActive:
    case CommandQuantity::kLongActive:
    case CommandQuantity::kBrakeActive:
      return TxQuantity::kEnable;
    case CommandQuantity::kSteerAngle:
      return TxQuantity::kSteerAngle;
    case CommandQuantity::kSteerTorque:
      return TxQuantity::kSteerTorque;
    case CommandQuantity::kAccel:
      return TxQuantity::kAccel;
    case CommandQuantity::kPropulsion:
      return TxQuantity::kPropulsion;
    case CommandQuantity::kBrakeDecel:
      return TxQuantity::kBrakeDecel;
    case CommandQuantity::kBrakeHold:
    case CommandQuantity::kStandstillHold:
      return TxQuantity::kBrakeHold;
    case CommandQuantity::kBrakeState:
      return TxQuantity::kBrakeState;
    case CommandQuantity::kGear:
      return TxQuantity::kGear;
    case CommandQuantity::kSteerRateLimit:
      return TxQuantity::kSteerRateLimit;
  }
  // Not a quantity: one the core does not know, so its expectation is NaN and never matches.
  return static_cast<TxQuantity>(safety::kTxQuantityCount);
}

CommandValues command_values(const Profile& profile, const safety::Actuation& a) {
  CommandValues v{};
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = safety::tx_expected(tx_quantity(static_cast<CommandQuantity>(i)), a, profile.limits);
  }
  return v;
}

dbc::Result<ProfileEncoder> ProfileEncoder::create(const Profile& profile,
                                                   safety::TimeNs control_period_ns) {
  if (control_period_ns <= 0) {
    return dbc::Error{fmt::format("control period must be > 0 ns, found {}", control_period_ns)};
  }
  std::vector<std::uint64_t> dividers;
  for (const auto& spec : profile.commands) {
    if (spec.cycle_ns % control_period_ns != 0) {
      return dbc::Error{fmt::format(
          "{}: command {} cycle {} ms is not a multiple of the control period {} ms",
          profile.yaml_path.string(), spec.name, static_cast<double>(spec.cycle_ns) / 1e6,
          static_cast<double>(control_period_ns) / 1e6)};
    }
    dividers.push_back(static_cast<std::uint64_t>(spec.cycle_ns / control_period_ns));
  }
  return ProfileEncoder(profile, std::move(dividers));
}

ProfileEncoder::ProfileEncoder(const Profile& profile, std::vector<std::uint64_t> dividers)
    : profile_(&profile), dividers_(std::move(dividers)) {
  for (const auto& spec : profile.commands) templates_.push_back(template_frame(*spec.message));
}

dbc::CanFrame ProfileEncoder::encode_message(std::size_t command_index, const CommandValues& values,
                                             std::uint64_t counter) const {
  const auto& spec = profile_->commands[command_index];
  const auto& m = *spec.message;
  dbc::CanFrame frame = templates_[command_index];
  for (const auto& field : spec.fields) {
    const double q = field.quantity >= 0 ? values[static_cast<std::size_t>(field.quantity)] : 0.0;
    bool saturated = false;  // the core's TX decode check sees it: the frame differs
    write_field(m, field, q, frame, saturated);
  }
  if (!spec.counter_signal.empty() || !spec.checksum_scheme.empty()) {
    (void)dbc::apply_integrity(m, frame, counter);  // cannot fail: frame has the message length
  }
  return frame;
}

void ProfileEncoder::encode(const safety::Actuation& actuation, const safety::TxTick& tick,
                            safety::FrameSink& sink) const {
  bool have_values = false;
  CommandValues values{};
  for (std::size_t i = 0; i < profile_->commands.size(); ++i) {
    const auto divider = dividers_[i];
    if (tick.cycle % divider != 0) continue;
    if (!have_values) {
      values = command_values(*profile_, actuation);
      have_values = true;
    }
    const auto& spec = profile_->commands[i];
    const std::uint64_t modulus = spec.counter_modulus == 0 ? 1 : spec.counter_modulus;
    sink.send(encode_message(i, values, (tick.cycle / divider) % modulus));
  }
}

}  // namespace zeus::vehicle
