#include "zeus/vehicle/decoder.hpp"

#include <fmt/format.h>

#include <cmath>

#include "zeus/dbc/integrity.hpp"
#include "zeus/vehicle/field.hpp"

namespace zeus::vehicle {
namespace {

safety::Gear to_gear(double q) {
  const auto g = static_cast<int>(std::lround(q));
  if (g < 0 || g >= safety::kGearCount) return safety::Gear::kNone;
  return static_cast<safety::Gear>(g);
}

// Writes one quantity into the report; fault handling is the caller's (it needs the bit).
void assign(ReportQuantity q, double v, safety::VehicleReport& r) {
  switch (q) {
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
      break;  // informational quantities stay in values()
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
      if (q == ReportQuantity::kFault) {
        if (values[static_cast<std::size_t>(q)] >= 0.5 && bit < 32) {
          report.dbw_fault_bits |= 1U << bit;
        }
        ++bit;
      } else {
        assign(q, values[static_cast<std::size_t>(q)], report);
      }
    }
  }
  report.dbw_fault = report.dbw_fault_bits != 0;
  report.has_wheel_speeds = maps_wheel_speeds(profile);
}

MessageIndex::MessageIndex(const std::vector<MessageSpec>& specs) {
  standard_.fill(-1);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const auto& m = *specs[i].message;
    if (m.extended) {
      extended_.emplace_back(m.id, i);
    } else {
      standard_[m.id & 0x7FF] = static_cast<std::int8_t>(i);
    }
  }
}

std::optional<std::size_t> MessageIndex::find(const dbc::CanFrame& frame) const {
  if (frame.error || frame.remote) return std::nullopt;
  if (!frame.extended) {
    if (frame.id > 0x7FF) return std::nullopt;
    const auto i = standard_[frame.id];
    if (i < 0) return std::nullopt;
    return static_cast<std::size_t>(i);
  }
  for (const auto& [id, i] : extended_) {
    if (id == frame.id) return i;
  }
  return std::nullopt;
}

FeedbackDecoder::FeedbackDecoder(const Profile& profile)
    : profile_(&profile), index_(profile.reports) {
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
  const auto found = index_.find(frame);
  if (!found) return std::nullopt;
  const auto& spec = profile_->reports[*found];
  const auto& m = *spec.message;
  if (frame.len < m.length) {
    ++malformed_;
    last_error_ = fmt::format("{} (0x{:X}): {} bytes, the DBC says {}", spec.name, frame.id,
                              frame.len, m.length);
    return std::nullopt;
  }
  safety::RxEvent event;
  event.message = static_cast<std::uint32_t>(*found);
  event.stamp_ns = stamp_ns;
  if (const auto counter = dbc::counter_value(m, frame)) {
    event.counter = static_cast<std::uint32_t>(*counter);
  }
  event.checksum_ok = spec.checksum_scheme.empty() || dbc::verify_checksum(m, frame);
  if (!event.checksum_ok) return event;  // the core faults on it; its values are not trusted

  for (std::size_t f = 0; f < spec.fields.size(); ++f) {
    const auto& field = spec.fields[f];
    const double value = read_field(m, field, frame);
    const auto q = static_cast<ReportQuantity>(field.quantity);
    values_[static_cast<std::size_t>(q)] = value;
    if (q == ReportQuantity::kFault) {
      const int bit = fault_bit_[*found][f];
      if (bit >= 0 && bit < 32) {
        const auto mask = 1U << bit;
        report_.dbw_fault_bits =
            value >= 0.5 ? (report_.dbw_fault_bits | mask) : (report_.dbw_fault_bits & ~mask);
      }
    } else {
      assign(q, value, report_);
    }
  }
  report_.dbw_fault = report_.dbw_fault_bits != 0;
  report_.stamp_ns = stamp_ns;
  return event;
}

}  // namespace zeus::vehicle
