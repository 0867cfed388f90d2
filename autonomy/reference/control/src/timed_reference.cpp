#include "zeus/reference/control/timed_reference.hpp"

namespace zeus::reference {

std::vector<VehicleState> timed_reference(const Path& path, const SpeedProfile& profile,
                                          const TimedReferenceRequest& request) {
  std::vector<VehicleState> out;
  out.reserve(static_cast<std::size_t>(request.horizon));
  for (int k = 1; k <= request.horizon; ++k) {
    const double t = request.now + k * request.dt - request.profile_start_time;
    const Kinematics kin = profile.at_time(t);
    const PathPoint p = path.at(kin.s);
    out.push_back({p.x, p.y, p.heading, kin.v});
  }
  return out;
}

}  // namespace zeus::reference
