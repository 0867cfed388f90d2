#include "zeus/link/command_adapter.hpp"

#include <fmt/format.h>

#include <cmath>

#include "zeus/link/wire_codes.hpp"
#include "zeus/safety/limits.hpp"

namespace zeus::link {

namespace {
dbc::Error error(const char* field, double value, std::string_view why) {
  return dbc::Error{fmt::format("{}={}: {}", field, value, why)};
}

// The core's geometry, so a curvature becomes the angle the core's lateral limits read back
// as that curvature: the profile's commanded angle, not always the road wheel's.
safety::Limits geometry(const AdapterConfig& config) {
  safety::Limits limits;
  limits.wheelbase_m = config.wheelbase_m;
  limits.steer_ratio = config.steer_ratio;
  return limits;
}
}  // namespace

Capabilities capabilities(const AdapterConfig& config) {
  Capabilities c;
  c.gear_by_wire = config.gear_by_wire;
  c.curvature_steering = config.wheelbase_m > 0.0 && config.steer_ratio > 0.0;
  return c;
}

dbc::Result<safety::Command> to_safety_command(const interface::Command& wire,
                                               std::int64_t received_mono_ns,
                                               const AdapterConfig& config) {
  safety::Command out;
  out.stamp_ns = received_mono_ns;
  out.sequence = wire.sequence_number;

  switch (wire.steer_mode) {
    case zeus_msgs_msg_Command_Constants_STEER_ANGLE:
      if (!std::isfinite(wire.steer_rad)) return error("steer_rad", wire.steer_rad, "not finite");
      out.steer_angle_rad = wire.steer_rad;
      break;
    case zeus_msgs_msg_Command_Constants_STEER_CURVATURE:
      if (!std::isfinite(wire.curvature_1pm)) {
        return error("curvature_1pm", wire.curvature_1pm, "not finite");
      }
      if (!(config.wheelbase_m > 0.0) || !(config.steer_ratio > 0.0)) {
        return error("steer_mode", wire.steer_mode,
                     "curvature steering needs the vehicle's wheelbase and steer ratio (not "
                     "configured)");
      }
      out.steer_angle_rad = safety::steer_from_curvature(geometry(config), wire.curvature_1pm);
      break;
    default:
      return error("steer_mode", wire.steer_mode, "unknown steering mode");
  }

  switch (wire.longitudinal_mode) {
    case zeus_msgs_msg_Command_Constants_LONGITUDINAL_ACCEL:
      if (!std::isfinite(wire.accel_mps2)) {
        return error("accel_mps2", wire.accel_mps2, "not finite");
      }
      out.accel_mps2 = wire.accel_mps2;
      break;
    case zeus_msgs_msg_Command_Constants_LONGITUDINAL_TORQUE:
      return error("longitudinal_mode", wire.longitudinal_mode,
                   "torque control is not supported by the safety core");
    default:
      return error("longitudinal_mode", wire.longitudinal_mode, "unknown mode");
  }

  if (!std::isfinite(wire.brake_fraction) || wire.brake_fraction < 0.0 ||
      wire.brake_fraction > 1.0) {
    return error("brake_fraction", wire.brake_fraction, "expected 0..1");
  }
  out.brake_decel_mps2 = wire.brake_fraction * config.full_brake_decel_mps2;

  if (wire.gear != zeus_msgs_msg_Command_Constants_GEAR_UNCHANGED) {
    const auto gear = gear_from_wire(wire.gear);
    if (!gear || *gear == safety::Gear::kNone) {
      return error("gear", wire.gear, "expected P, R, N, D or unchanged (255)");
    }
    if (!config.gear_by_wire) {
      return error("gear", wire.gear,
                   fmt::format("the vehicle profile {} has no gear command: the gear is not by "
                               "wire (shift by hand; send gear unchanged, 255)",
                               config.vehicle_profile));
    }
    out.gear = *gear;
  }
  return out;
}

}  // namespace zeus::link
