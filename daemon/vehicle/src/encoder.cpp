#include "zeus/vehicle_adapter/encoder.hpp"

#include <fmt/format.h>

namespace zeus::vehicle_adapter {

using vehicle::CommandQuantity;
using vehicle::CommandValues;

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

CommandValues command_values(const safety::Limits& limits, const safety::Actuation& a) {
  CommandValues v{};
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = safety::tx_expected(tx_quantity(static_cast<CommandQuantity>(i)), a, limits);
  }
  return v;
}

dbc::Result<ProfileEncoder> ProfileEncoder::create(const SafetyProfile& profile,
                                                   safety::TimeNs control_period_ns) {
  if (control_period_ns <= 0) {
    return dbc::Error{fmt::format("control period must be > 0 ns, found {}", control_period_ns)};
  }
  std::vector<std::uint64_t> dividers;
  for (const auto& spec : profile.car.commands) {
    if (spec.cycle_ns % control_period_ns != 0) {
      return dbc::Error{fmt::format(
          "{}: command {} cycle {} ms is not a multiple of the control period {} ms",
          profile.car.yaml_path.string(), spec.name, static_cast<double>(spec.cycle_ns) / 1e6,
          static_cast<double>(control_period_ns) / 1e6)};
    }
    dividers.push_back(static_cast<std::uint64_t>(spec.cycle_ns / control_period_ns));
  }
  return ProfileEncoder(profile, std::move(dividers));
}

ProfileEncoder::ProfileEncoder(const SafetyProfile& profile, std::vector<std::uint64_t> dividers)
    : profile_(&profile), dividers_(std::move(dividers)), frames_(profile.car) {}

void ProfileEncoder::encode(const safety::Actuation& actuation, const safety::TxTick& tick,
                            safety::FrameSink& sink) const {
  bool have_values = false;
  CommandValues values{};
  const auto& commands = profile_->car.commands;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const auto divider = dividers_[i];
    if (tick.cycle % divider != 0) continue;
    if (!have_values) {
      values = command_values(profile_->limits, actuation);
      have_values = true;
    }
    const std::uint64_t modulus =
        commands[i].counter_modulus == 0 ? 1 : commands[i].counter_modulus;
    sink.send(frames_.encode(i, values, (tick.cycle / divider) % modulus));
  }
}

}  // namespace zeus::vehicle_adapter
