// The controller's reference: where the plan says the car should be at each of the horizon's
// instants, found by running the speed profile forward in time from its start (closed form on
// each constant-acceleration piece) and placing each arc length on the path, with the path's
// heading and the profile's speed.
#pragma once

#include <vector>

#include "zeus/reference/common/path.hpp"
#include "zeus/reference/common/speed_profile.hpp"
#include "zeus/reference/control/bicycle.hpp"

namespace zeus::reference {

struct TimedReferenceRequest {
  double profile_start_time = 0;  // time the profile's t = 0 refers to
  double now = 0;                 // time of the controller's current state
  int horizon = 20;
  double dt = 0.1;
};

// States at now + dt, ..., now + horizon * dt. Arc lengths are the path's (the profile is
// planned along the same path).
std::vector<VehicleState> timed_reference(const Path& path, const SpeedProfile& profile,
                                          const TimedReferenceRequest& request);

}  // namespace zeus::reference
