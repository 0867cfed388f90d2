#include "zeus/vehicle/encoder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "zeus/dbc/codec.hpp"
#include "zeus/dbc/integrity.hpp"
#include "zeus/vehicle/field.hpp"

namespace zeus::vehicle {
namespace {

double flag(bool b) {
  return b ? 1.0 : 0.0;
}

void set(CommandValues& v, CommandQuantity q, double value) {
  v[static_cast<std::size_t>(q)] = value;
}

}  // namespace

CommandValues command_values(const Profile& profile, const safety::Actuation& a,
                             double steer_torque_value) {
  CommandValues v{};
  const double on = flag(a.enable);
  set(v, CommandQuantity::kEnable, on);
  set(v, CommandQuantity::kSteerActive, on);
  set(v, CommandQuantity::kLongActive, on);
  set(v, CommandQuantity::kBrakeActive, on);
  set(v, CommandQuantity::kSteerAngle, a.steer_angle_rad);
  set(v, CommandQuantity::kSteerTorque, a.enable ? steer_torque_value : 0.0);
  set(v, CommandQuantity::kAccel, a.accel_mps2);
  // The powertrain serves accelerations down to propulsion_min; the friction brake the rest
  // (the core's split: its safe stop reasons about these same two values).
  set(v, CommandQuantity::kPropulsion, safety::propulsion_mps2(profile.limits, a));
  const double brake = safety::friction_brake_mps2(profile.limits, a);
  set(v, CommandQuantity::kBrakeDecel, brake);
  set(v, CommandQuantity::kBrakeHold, flag(a.brake_hold));
  set(v, CommandQuantity::kStandstillHold, flag(a.brake_hold));
  const double state = !a.enable ? 0.0 : (a.brake_hold ? 2.0 : (brake > 0.0 ? 1.0 : 0.0));
  set(v, CommandQuantity::kBrakeState, state);
  set(v, CommandQuantity::kGear, static_cast<double>(a.gear));
  double fastest = 0.0;
  for (const auto& point : profile.limits.steer_rate_table) {
    fastest = std::max(fastest, point.max_rate_radps);
  }
  set(v, CommandQuantity::kSteerRateLimit, fastest);
  return v;
}

double steer_torque(const SteerTorqueHook& hook, const safety::Actuation& actuation,
                    const safety::VehicleReport& measured, SteerTorqueState& state) {
  if (!actuation.enable) {
    state.last_torque = 0.0;
    return 0.0;
  }
  double desired = hook.kp_per_rad * (actuation.steer_angle_rad - measured.steer_angle_rad);
  // Panda-style driver limit: the harder the driver steers against us, the less we may apply.
  const double driver = measured.driver_torque_nm * hook.driver_torque_per_nm;
  const double hi =
      std::max(std::min(hook.max_torque,
                        hook.max_torque + (hook.driver_allowance + driver) * hook.driver_factor),
               0.0);
  const double lo =
      std::min(std::max(-hook.max_torque,
                        -hook.max_torque + (-hook.driver_allowance + driver) * hook.driver_factor),
               0.0);
  desired = std::clamp(desired, lo, hi);
  const double last = state.last_torque;
  const double up = last + (last >= 0.0 ? hook.max_rate_up : hook.max_rate_down);
  const double down = last - (last > 0.0 ? hook.max_rate_down : hook.max_rate_up);
  const double torque = std::round(std::clamp(desired, down, up));
  state.last_torque = torque;
  return torque;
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
  for (const auto& spec : profile.commands) {
    templates_.push_back(template_frame(*spec.message));
    carries_torque_.push_back(std::any_of(spec.fields.begin(), spec.fields.end(), [](auto& f) {
      return f.quantity == static_cast<int>(CommandQuantity::kSteerTorque);
    }));
  }
}

dbc::CanFrame ProfileEncoder::encode_message(std::size_t command_index, const CommandValues& values,
                                             std::uint64_t counter) const {
  const auto& spec = profile_->commands[command_index];
  const auto& m = *spec.message;
  dbc::CanFrame frame = templates_[command_index];
  for (const auto& field : spec.fields) {
    const double q = field.quantity >= 0 ? values[static_cast<std::size_t>(field.quantity)] : 0.0;
    bool saturated = false;
    write_field(m, field, q, frame, saturated);
    if (saturated) ++saturations_;
  }
  if (!spec.counter_signal.empty() || !spec.checksum_scheme.empty()) {
    (void)dbc::apply_integrity(m, frame, counter);  // cannot fail: frame has the message length
  }
  return frame;
}

void ProfileEncoder::encode(const safety::Actuation& actuation, const safety::TxTick& tick,
                            safety::FrameSink& sink) const {
  // The hook runs once per torque-carrying frame (its rate limits are per frame).
  double torque = 0.0;
  if (profile_->hooks.steer_torque_from_angle) {
    for (std::size_t i = 0; i < profile_->commands.size(); ++i) {
      if (carries_torque_[i] && tick.cycle % dividers_[i] == 0) {
        torque = steer_torque(*profile_->hooks.steer_torque_from_angle, actuation, measured_,
                              torque_state_);
        break;
      }
    }
  }
  bool have_values = false;
  CommandValues values{};
  for (std::size_t i = 0; i < profile_->commands.size(); ++i) {
    const auto divider = dividers_[i];
    if (tick.cycle % divider != 0) continue;
    if (!have_values) {
      values = command_values(*profile_, actuation, torque);
      have_values = true;
    }
    const auto& spec = profile_->commands[i];
    const std::uint64_t modulus = spec.counter_modulus == 0 ? 1 : spec.counter_modulus;
    sink.send(encode_message(i, values, (tick.cycle / divider) % modulus));
  }
}

}  // namespace zeus::vehicle
