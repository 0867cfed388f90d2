#include "zeus/sim_vehicle/dbw_ecu.hpp"

#include <cmath>

#include "zeus/dbc/integrity.hpp"

namespace zeus::sim_vehicle {
namespace {

using vehicle::CommandQuantity;
using vehicle::FaultKind;
using vehicle::ReportQuantity;

constexpr std::uint32_t bit(FaultKind kind) {
  return 1U << static_cast<unsigned>(kind);
}
constexpr std::uint32_t kCommandFaults =
    bit(FaultKind::kCmdTimeout) | bit(FaultKind::kCmdCounter) | bit(FaultKind::kCmdChecksum);
constexpr double kTrackWidthM = 1.6;
constexpr double kBarPerMps2 = 10.0;  // brake pressure per m/s^2 of friction deceleration

std::size_t idx(CommandQuantity q) {
  return static_cast<std::size_t>(q);
}
std::size_t idx(ReportQuantity q) {
  return static_cast<std::size_t>(q);
}

}  // namespace

const char* to_string(EcuState state) {
  switch (state) {
    case EcuState::kStandby:
      return "standby";
    case EcuState::kEnabled:
      return "enabled";
    case EcuState::kOverride:
      return "override";
    case EcuState::kFault:
      return "fault";
  }
  return "?";
}

DbwEcu::DbwEcu(const vehicle::Profile& profile, EcuParams params)
    : profile_(&profile),
      params_(params),
      decoder_(profile),
      tracks_(profile.commands.size()),
      accepted_(profile.commands.size()) {
  for (std::size_t i = 0; i < profile.commands.size(); ++i) {
    if (decoder_.carries(i, CommandQuantity::kEnable)) enable_message_ = i;
  }
}

void DbwEcu::disengage(EcuState why, const std::string& event) {
  if (status_.enabled) ++status_.disengagements;
  status_.enabled = false;
  status_.state = why;
  status_.last_event = event;
  needs_release_ = true;
}

bool DbwEcu::fresh(std::size_t message, std::int64_t now_ns) const {
  const auto last = tracks_[message].last_ok_ns;
  return last > 0 && now_ns - last <= params_.command_timeout_ns;
}

bool DbwEcu::actuator_requested(std::int64_t now_ns) const {
  for (std::size_t i = 0; i < accepted_.size(); ++i) {
    if (!fresh(i, now_ns)) continue;
    const auto& v = accepted_[i];
    if (v[idx(CommandQuantity::kSteerActive)] >= 0.5 ||
        v[idx(CommandQuantity::kLongActive)] >= 0.5 ||
        v[idx(CommandQuantity::kBrakeActive)] >= 0.5) {
      return true;
    }
  }
  return false;
}

void DbwEcu::on_frame(const dbc::CanFrame& frame, std::int64_t now_ns) {
  const auto rx = decoder_.decode(frame);
  if (!rx) return;
  const auto& spec = profile_->commands[rx->message];
  if (!rx->length_ok) {
    ++status_.commands_bad_length;
    return;
  }
  auto& track = tracks_[rx->message];
  if (!rx->checksum_ok) {
    ++status_.commands_bad_checksum;
    if (status_.enabled) {
      status_.faults |= bit(FaultKind::kCmdChecksum);
      disengage(EcuState::kFault, "bad checksum on " + spec.name);
    }
    return;
  }
  const bool in_sequence = !rx->counter || !track.last_counter ||
                           dbc::counter_follows(*spec.message, *track.last_counter, *rx->counter);
  track.last_counter = rx->counter;  // resynchronise on whatever arrived
  if (!in_sequence) {
    // Not a valid command (a stuck sender repeating itself, or a second sender on the bus):
    // never applied, refreshes no timeout, and faults an engaged ECU.
    ++status_.commands_bad_counter;
    if (status_.enabled) {
      status_.faults |= bit(FaultKind::kCmdCounter);
      disengage(EcuState::kFault, "counter did not increment on " + spec.name);
    }
    return;
  }
  track.last_ok_ns = now_ns;
  ++status_.commands_ok;
  accepted_[rx->message] = decoder_.message_values(rx->message);

  if (enable_message_) {
    if (rx->message != *enable_message_) return;
    enable_requested_ = accepted_[rx->message][idx(CommandQuantity::kEnable)] >= 0.5;
  } else {
    // No enable message (e.g. GM): engaged while any actuator is asked to be active.
    enable_requested_ = actuator_requested(now_ns);
  }
  if (!enable_requested_) {
    // "0 releases every actuator to the driver", at once (not at the next tick). Releasing is
    // also the operator's acknowledgement: command faults clear, re-enable allowed.
    if (status_.enabled) {
      status_.enabled = false;
      status_.state = EcuState::kStandby;
      status_.last_event = "released (enable request 0)";
    }
    needs_release_ = false;
    status_.faults &= ~kCommandFaults;
  }
}

void DbwEcu::update(std::int64_t now_ns, const DriverInput& driver) {
  now_ns_ = now_ns;
  status_.override_steer = std::abs(driver.steer_torque_nm) > params_.override_steer_torque_nm;
  status_.override_accel = driver.accel_pedal_pct > params_.override_pedal_pct;
  status_.override_brake = driver.brake_pedal_pct > params_.override_pedal_pct;
  const bool overriding =
      status_.override_steer || status_.override_accel || status_.override_brake;

  bool commands_fresh = false;
  if (enable_message_) {
    commands_fresh = fresh(*enable_message_, now_ns);
  } else {
    for (std::size_t i = 0; i < tracks_.size(); ++i) commands_fresh |= fresh(i, now_ns);
    // Each actuator's own command going stale releases it; with none left asked, disengage.
    enable_requested_ = actuator_requested(now_ns);
  }
  const std::uint32_t faults = status_.faults | injected_faults_;

  if (ignoring_enable_) {
    if (status_.enabled) disengage(EcuState::kStandby, "ignoring the enable");
  } else if (status_.enabled) {
    if (overriding) {
      disengage(EcuState::kOverride, "driver override");
    } else if (!commands_fresh) {
      ++status_.timeouts;
      status_.faults |= bit(FaultKind::kCmdTimeout);
      disengage(EcuState::kFault, "command timeout");
    } else if (faults != 0) {
      disengage(EcuState::kFault, "fault");
    } else if (!enable_requested_) {
      status_.enabled = false;
      status_.last_event = "released (no actuator requested)";
    }
  } else if (enable_requested_ && !needs_release_ && commands_fresh && faults == 0 && !overriding) {
    status_.enabled = true;
    status_.last_event = "enabled";
  }
  if (status_.enabled) {
    status_.state = EcuState::kEnabled;
  } else if ((status_.faults | injected_faults_) != 0) {
    status_.state = EcuState::kFault;
  } else if (overriding) {
    status_.state = EcuState::kOverride;
  } else {
    status_.state = EcuState::kStandby;
  }
}

ActuatorRequest DbwEcu::request() const {
  ActuatorRequest r;
  if (!status_.enabled) return r;
  const auto& ecu = profile_->ecu;
  const double ratio = ecu.steer_ratio > 0.0 ? ecu.steer_ratio : 1.0;
  for (std::size_t i = 0; i < profile_->commands.size(); ++i) {
    if (!fresh(i, now_ns_)) continue;  // each actuator releases on its own stale command
    const auto& v = accepted_[i];
    const auto has = [&](CommandQuantity q) { return decoder_.carries(i, q); };
    if (has(CommandQuantity::kSteerAngle)) {
      r.steer_active =
          !has(CommandQuantity::kSteerActive) || v[idx(CommandQuantity::kSteerActive)] >= 0.5;
      r.steer_angle_rad = v[idx(CommandQuantity::kSteerAngle)] / ratio;
      if (has(CommandQuantity::kSteerRateLimit)) {
        r.steer_rate_limit_radps = v[idx(CommandQuantity::kSteerRateLimit)] / ratio;
      }
    }
    if (has(CommandQuantity::kSteerTorque) && ecu.steer_torque_max) {
      r.steer_torque_mode = true;
      r.steer_active =
          !has(CommandQuantity::kSteerActive) || v[idx(CommandQuantity::kSteerActive)] >= 0.5;
      r.steer_torque_norm = v[idx(CommandQuantity::kSteerTorque)] / *ecu.steer_torque_max;
    }
    if (has(CommandQuantity::kPropulsion) || has(CommandQuantity::kAccel)) {
      r.long_active =
          !has(CommandQuantity::kLongActive) || v[idx(CommandQuantity::kLongActive)] >= 0.5;
      r.accel_mps2 = has(CommandQuantity::kPropulsion) ? v[idx(CommandQuantity::kPropulsion)]
                                                       : v[idx(CommandQuantity::kAccel)];
    }
    if (has(CommandQuantity::kBrakeDecel)) {
      r.brake_active =
          !has(CommandQuantity::kBrakeActive) || v[idx(CommandQuantity::kBrakeActive)] >= 0.5;
      r.brake_decel_mps2 = std::max(0.0, v[idx(CommandQuantity::kBrakeDecel)]);
    }
    if ((has(CommandQuantity::kBrakeHold) && v[idx(CommandQuantity::kBrakeHold)] >= 0.5) ||
        (has(CommandQuantity::kStandstillHold) &&
         v[idx(CommandQuantity::kStandstillHold)] >= 0.5) ||
        (has(CommandQuantity::kBrakeState) &&
         std::lround(v[idx(CommandQuantity::kBrakeState)]) == 2)) {
      r.brake_hold = true;
    }
    if (has(CommandQuantity::kGear)) {
      const auto g = std::lround(v[idx(CommandQuantity::kGear)]);
      if (g >= 0 && g < vehicle::kGearCount) r.gear_request = static_cast<Gear>(g);
    }
  }
  return r;
}

vehicle::ReportValues DbwEcu::report_values(const VehicleState& s, const DriverInput& driver,
                                            const VehicleParams& params) const {
  (void)params;
  vehicle::ReportValues v{};
  const double ratio = profile_->ecu.steer_ratio > 0.0 ? profile_->ecu.steer_ratio : 1.0;
  const auto req = request();
  v[idx(ReportQuantity::kSpeed)] = s.speed_mps;
  v[idx(ReportQuantity::kSteerAngle)] = s.steer_rad * ratio;
  v[idx(ReportQuantity::kSteerRate)] = s.steer_rate_radps * ratio;
  v[idx(ReportQuantity::kDriverTorque)] = driver.steer_torque_nm;
  const double half_track_yaw = s.yaw_rate_radps * kTrackWidthM / 2.0;
  v[idx(ReportQuantity::kWheelSpeedFL)] = s.speed_mps - half_track_yaw;
  v[idx(ReportQuantity::kWheelSpeedFR)] = s.speed_mps + half_track_yaw;
  v[idx(ReportQuantity::kWheelSpeedRL)] = s.speed_mps - half_track_yaw;
  v[idx(ReportQuantity::kWheelSpeedRR)] = s.speed_mps + half_track_yaw;
  v[idx(ReportQuantity::kAccelPedal)] = driver.accel_pedal_pct / 100.0;
  v[idx(ReportQuantity::kBrakePedal)] = driver.brake_pedal_pct / 100.0;
  v[idx(ReportQuantity::kGear)] = static_cast<double>(s.gear);
  v[idx(ReportQuantity::kDbwEnabled)] = status_.enabled ? 1.0 : 0.0;
  v[idx(ReportQuantity::kOverrideSteer)] = status_.override_steer ? 1.0 : 0.0;
  v[idx(ReportQuantity::kOverrideAccel)] = status_.override_accel ? 1.0 : 0.0;
  v[idx(ReportQuantity::kOverrideBrake)] = status_.override_brake ? 1.0 : 0.0;
  v[idx(ReportQuantity::kLongAccel)] = s.accel_mps2;
  v[idx(ReportQuantity::kYawRate)] = s.yaw_rate_radps;
  v[idx(ReportQuantity::kBrakePressure)] = s.brake_mps2 * kBarPerMps2;
  v[idx(ReportQuantity::kSteerEnabled)] = req.steer_active ? 1.0 : 0.0;
  v[idx(ReportQuantity::kLongEnabled)] = req.long_active ? 1.0 : 0.0;
  v[idx(ReportQuantity::kBrakeEnabled)] = req.brake_active ? 1.0 : 0.0;
  v[idx(ReportQuantity::kGearRejected)] = s.gear_rejected ? 1.0 : 0.0;
  v[idx(ReportQuantity::kGearRejectReason)] = static_cast<double>(s.gear_reject_reason);
  v[idx(ReportQuantity::kEcuState)] = static_cast<double>(status_.state);
  return v;
}

}  // namespace zeus::sim_vehicle
