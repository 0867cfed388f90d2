// panda's GM steering-torque rule, and the checks of its configuration.
#pragma once

#include <optional>
#include <string>

#include "zeus/safety/core.hpp"

namespace zeus::safety::detail {

// The torque for one torque frame: the proportional law on the measured angle, clamped to
// ±max_torque narrowed by the driver's torque, then rate-limited from `last_torque`; rounded
// to whole actuator units (what the signal carries).
double limit_steer_torque(const SteerTorqueLimits& limits, double target_rad,
                          const VehicleReport& measured, double last_torque);

// First problem with Limits::steer_torque / propulsion_min_mps2 / Config::decoder, or ok.
dbc::Result<void> validate_frame_rules(const Config& config);

}  // namespace zeus::safety::detail
