// The defaults of the two limits the car's own side reads as well as the safety core: the
// simulated ECU (vehicle::EcuSettings) and the core (safety::Limits) start from these, so a
// profile that leaves them out means the same car to both.
#pragma once

namespace zeus::vehicle {

// limits.steer_ratio: commanded steering angle / road-wheel angle.
inline constexpr double kDefaultSteerRatio = 15.0;
// limits.override_steer_torque_nm: a driver torque above this is an override.
inline constexpr double kDefaultOverrideSteerTorqueNm = 3.0;

}  // namespace zeus::vehicle
