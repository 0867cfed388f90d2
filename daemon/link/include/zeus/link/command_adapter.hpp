// Wire command (zeus_msgs Command_) -> safety-core command, pure. The wire allows modes the
// safety core does not (curvature, torque, brake as a fraction); this is where they are
// converted or refused, the error message naming the field and value ("<field>=<value>: why").
#pragma once

#include <cstdint>
#include <string>

#include "zeus/dbc/result.hpp"
#include "zeus/interface/messages.hpp"
#include "zeus/safety/command.hpp"

namespace zeus::link {

struct AdapterConfig {
  // brake_fraction 1.0 is this deceleration (the vehicle profile's full friction braking).
  double full_brake_decel_mps2 = 8.0;
  // Both > 0 enable curvature commands. A curvature becomes the profile's commanded angle
  // (safety::steer_from_curvature: steer_ratio * atan(wheelbase * curvature)), the angle
  // steer_rad means on the wire: the steering wheel's on GM, the road wheel's on zeus_dbw.
  double wheelbase_m = 0.0;
  double steer_ratio = 0.0;  // the profile's Limits::steer_ratio
  // The vehicle profile's name and whether it has a gear command: without one a command asking
  // for a gear is refused (the car cannot shift by wire), and the status says so to clients.
  std::string vehicle_profile{};
  bool gear_by_wire = true;
};

// What the status tells clients the car can be commanded to do.
struct Capabilities {
  bool gear_by_wire = false;
  bool curvature_steering = false;
  bool torque_longitudinal = false;  // the safety core has no torque control
};
Capabilities capabilities(const AdapterConfig& config);

// received_mono_ns becomes the core command's stamp (the core times commands on its own clock).
// A refusal's message is "<field>=<value>: why", what the rejection counters and status show.
dbc::Result<safety::Command> to_safety_command(const interface::Command& wire,
                                               std::int64_t received_mono_ns,
                                               const AdapterConfig& config);

}  // namespace zeus::link
