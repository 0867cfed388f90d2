// The TX decode check: what each command quantity must be for an actuation, and the comparison
// with what a frame says.
#include "zeus/safety/frame_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zeus::safety {
namespace {

double flag(bool b) {
  return b ? 1.0 : 0.0;
}

double fastest_steer_rate(const Limits& limits) {
  double fastest = 0.0;
  for (const RateBreakpoint& point : limits.steer_rate_table) {
    fastest = std::max(fastest, point.max_rate_radps);
  }
  return fastest;
}

}  // namespace

double tx_expected(TxQuantity quantity, const Actuation& a, const Limits& limits) {
  switch (quantity) {
    case TxQuantity::kEnable:
      return flag(a.enable);
    case TxQuantity::kSteerAngle:
      return a.steer_angle_rad;
    case TxQuantity::kSteerTorque:
      return a.enable ? a.steer_torque : 0.0;
    case TxQuantity::kAccel:
      return a.accel_mps2;
    case TxQuantity::kPropulsion:
      return propulsion_mps2(limits, a);
    case TxQuantity::kBrakeDecel:
      return friction_brake_mps2(limits, a);
    case TxQuantity::kBrakeHold:
      return flag(a.brake_hold);
    case TxQuantity::kBrakeState:
      if (!a.enable) return 0.0;
      if (a.brake_hold) return 2.0;
      return friction_brake_mps2(limits, a) > 0.0 ? 1.0 : 0.0;
    case TxQuantity::kGear:
      return static_cast<double>(a.gear);
    case TxQuantity::kSteerRateLimit:
      return fastest_steer_rate(limits);
  }
  return std::numeric_limits<double>::quiet_NaN();  // a quantity this core does not know
}

bool matches(const DecodedCommand& decoded, const Actuation& actuation, const Limits& limits) {
  if (!decoded.intact) return false;
  return std::all_of(decoded.values.begin(), decoded.values.end(), [&](const TxValue& v) {
    // Written so that NaN on either side is a mismatch.
    return std::fabs(v.value - tx_expected(v.quantity, actuation, limits)) <= v.tolerance;
  });
}

}  // namespace zeus::safety
