#include "zeus/vehicle_adapter/decoder.hpp"

#include <fmt/format.h>

#include <cmath>

namespace zeus::vehicle_adapter {
namespace {

using vehicle::Profile;
using vehicle::ReportQuantity;
using vehicle::ReportValues;

safety::Gear to_gear(double q) {
  const auto g = static_cast<int>(std::lround(q));
  if (g < 0 || g >= safety::kGearCount) return safety::Gear::kNone;
  return static_cast<safety::Gear>(g);
}

// Writes one quantity into the report. A fault field sets or clears its own bit of
// dbw_fault_bits, numbered over the profile's fault fields in order: `fault_bit()` says which
// (asked only for a fault field). One switch for every quantity, the fault included, so the
// per-field path takes a single jump.
template <class FaultBit>
void assign(ReportQuantity q, double v, FaultBit&& fault_bit, safety::VehicleReport& r) {
  // The quantities after kFault are informational: they stay in values(), and the switch's
  // jump table stays that of the quantities the core reads.
  if (q > ReportQuantity::kFault) return;
  switch (q) {
    case ReportQuantity::kFault: {
      const int bit = fault_bit();
      if (bit >= 0 && bit < 32) {
        const auto mask = 1U << bit;
        r.dbw_fault_bits = v >= 0.5 ? (r.dbw_fault_bits | mask) : (r.dbw_fault_bits & ~mask);
      }
      break;
    }
    case ReportQuantity::kSpeed:
      r.speed_mps = v;
      break;
    case ReportQuantity::kSteerAngle:
      r.steer_angle_rad = v;
      break;
    case ReportQuantity::kSteerRate:
      r.steer_rate_radps = v;
      break;
    case ReportQuantity::kDriverTorque:
      r.driver_torque_nm = v;
      break;
    case ReportQuantity::kWheelSpeedFL:
      r.wheel_speed_mps[0] = v;
      break;
    case ReportQuantity::kWheelSpeedFR:
      r.wheel_speed_mps[1] = v;
      break;
    case ReportQuantity::kWheelSpeedRL:
      r.wheel_speed_mps[2] = v;
      break;
    case ReportQuantity::kWheelSpeedRR:
      r.wheel_speed_mps[3] = v;
      break;
    case ReportQuantity::kAccelPedal:
      r.accel_pedal = v;
      break;
    case ReportQuantity::kBrakePedal:
      r.brake_pedal = v;
      break;
    case ReportQuantity::kGear:
      r.gear = to_gear(v);
      break;
    case ReportQuantity::kDbwEnabled:
      r.dbw_enabled = v >= 0.5;
      break;
    case ReportQuantity::kOverrideSteer:
      r.override_steer = v >= 0.5;
      break;
    case ReportQuantity::kOverrideAccel:
      r.override_accel = v >= 0.5;
      break;
    case ReportQuantity::kOverrideBrake:
      r.override_brake = v >= 0.5;
      break;
    default:
      break;
  }
}

// The profile maps all four wheel speeds: the core may cross-check them with the vehicle speed.
bool maps_wheel_speeds(const Profile& profile) {
  int mapped = 0;
  for (const auto& spec : profile.reports) {
    for (const auto& field : spec.fields) {
      const auto q = static_cast<ReportQuantity>(field.quantity);
      mapped += q == ReportQuantity::kWheelSpeedFL || q == ReportQuantity::kWheelSpeedFR ||
                q == ReportQuantity::kWheelSpeedRL || q == ReportQuantity::kWheelSpeedRR;
    }
  }
  return mapped >= 4;
}

}  // namespace

void apply_report_values(const Profile& profile, const ReportValues& values,
                         safety::VehicleReport& report) {
  int bit = 0;
  report.dbw_fault_bits = 0;
  for (const auto& spec : profile.reports) {
    for (const auto& field : spec.fields) {
      const auto q = static_cast<ReportQuantity>(field.quantity);
      assign(
          q, values[static_cast<std::size_t>(q)], [&bit] { return bit++; }, report);
    }
  }
  report.dbw_fault = report.dbw_fault_bits != 0;
  report.has_wheel_speeds = maps_wheel_speeds(profile);
}

FeedbackDecoder::FeedbackDecoder(const Profile& profile) : profile_(&profile), frames_(profile) {
  report_.has_wheel_speeds = maps_wheel_speeds(profile);
  int bit = 0;
  for (const auto& spec : profile.reports) {
    auto& bits = fault_bit_.emplace_back();
    for (const auto& field : spec.fields) {
      bits.push_back(field.quantity == static_cast<int>(ReportQuantity::kFault) ? bit++ : -1);
    }
  }
}

std::optional<safety::RxEvent> FeedbackDecoder::decode(const dbc::CanFrame& frame,
                                                       safety::TimeNs stamp_ns) {
  // One pass over the fields: each quantity goes straight into the core's report.
  vehicle::FrameRx rx;
  const bool is_report = frames_.decode(
      frame, rx,
      [this](std::size_t message, std::size_t f, const vehicle::FieldSpec& field, double value) {
        assign(
            static_cast<ReportQuantity>(field.quantity), value,
            [&] { return fault_bit_[message][f]; }, report_);
      });
  if (!is_report) return std::nullopt;
  if (!rx.length_ok) {
    const auto& spec = profile_->reports[rx.message];
    ++malformed_;
    last_error_ = fmt::format("{} (0x{:X}): {} bytes, the DBC says {}", spec.name, frame.id,
                              frame.len, spec.message->length);
    return std::nullopt;
  }
  safety::RxEvent event;
  event.message = static_cast<std::uint32_t>(rx.message);
  event.stamp_ns = stamp_ns;
  if (rx.counter) event.counter = static_cast<std::uint32_t>(*rx.counter);
  event.checksum_ok = rx.checksum_ok;
  if (!event.checksum_ok) return event;  // the core faults on it; its values are not trusted
  report_.dbw_fault = report_.dbw_fault_bits != 0;
  report_.stamp_ns = stamp_ns;
  return event;
}

}  // namespace zeus::vehicle_adapter
