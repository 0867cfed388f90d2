#include "zeus/sim_vehicle/vehicle_model.hpp"

#include <algorithm>
#include <cmath>

namespace zeus::sim_vehicle {
namespace {

constexpr double kSubstepS = 1e-3;
// Driver steering: a hand on the wheel turns the road wheels at this rate per Nm.
constexpr double kDriverSteerRadpsPerNm = 0.05;
// Brake the ECU applies to hold the car when asked to hold at standstill.
constexpr double kHoldDecelMps2 = 3.0;
// Brake deceleration above which the transmission considers "brake held".
constexpr double kBrakeHeldMps2 = 0.5;

double lag(double current, double target, double tau_s, double dt_s) {
  if (tau_s <= 0.0) return target;
  return current + (target - current) * (1.0 - std::exp(-dt_s / tau_s));
}

double sign(double v) {
  return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

double gear_direction(Gear gear) {
  switch (gear) {
    case Gear::kDrive:
      return 1.0;
    case Gear::kReverse:
      return -1.0;
    default:
      return 0.0;
  }
}

}  // namespace

VehicleModel::VehicleModel(VehicleParams params) : params_(params) {
  const auto delay_steps =
      static_cast<std::size_t>(std::lround(params_.propulsion_delay_s / kSubstepS));
  propulsion_pipeline_.assign(delay_steps, 0.0);
}

bool VehicleModel::at_standstill() const {
  return std::abs(state_.speed_mps) <= params_.standstill_speed_mps;
}

void VehicleModel::step(const ActuatorRequest& request, const DriverInput& driver, double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  double left_s = dt_s;
  while (left_s > 1e-12) {
    const double h = std::min(kSubstepS, left_s);
    substep(request, driver, h);
    left_s -= h;
  }
}

void VehicleModel::substep(const ActuatorRequest& request, const DriverInput& driver, double dt_s) {
  update_gear(request, driver);
  update_steering(request, driver, dt_s);
  update_longitudinal(request, driver, dt_s);

  // Kinematic bicycle about the rear axle, with a speed-dependent understeer term so that
  // the yaw response saturates at speed like a real tyre-limited car.
  const double v = state_.speed_mps;
  const double v_ratio = v / params_.characteristic_speed_mps;
  state_.yaw_rate_radps =
      v * std::tan(state_.steer_rad) / (params_.wheelbase_m * (1.0 + v_ratio * v_ratio));
  state_.yaw_rad = std::remainder(state_.yaw_rad + state_.yaw_rate_radps * dt_s, 2.0 * M_PI);
  state_.x_m += v * std::cos(state_.yaw_rad) * dt_s;
  state_.y_m += v * std::sin(state_.yaw_rad) * dt_s;
  state_.distance_m += std::abs(v) * dt_s;
  state_.stamp_ns += static_cast<std::int64_t>(std::llround(dt_s * 1e9));
}

void VehicleModel::update_gear(const ActuatorRequest& request, const DriverInput& driver) {
  if (request.gear_request == Gear::kNone || request.gear_request == state_.gear) {
    state_.gear_rejected = false;
    state_.gear_reject_reason = 0;
    return;
  }
  const bool brake_held = state_.brake_mps2 > kBrakeHeldMps2 || request.brake_hold ||
                          driver.brake_pedal_pct > 10.0 ||
                          (request.brake_active && request.brake_decel_mps2 > kBrakeHeldMps2);
  if (!at_standstill()) {
    state_.gear_rejected = true;
    state_.gear_reject_reason = 1;
  } else if (!brake_held && request.gear_request != Gear::kPark) {
    state_.gear_rejected = true;
    state_.gear_reject_reason = 2;
  } else {
    state_.gear = request.gear_request;
    state_.gear_rejected = false;
    state_.gear_reject_reason = 0;
  }
}

void VehicleModel::update_steering(const ActuatorRequest& request, const DriverInput& driver,
                                   double dt_s) {
  const double max_rate = params_.max_steer_rate_radps;
  if (request.steer_active && !request.steer_torque_mode) {
    const double target =
        std::clamp(request.steer_angle_rad, -params_.max_steer_rad, params_.max_steer_rad);
    const double rate = request.steer_rate_limit_radps > 0.0
                            ? std::min(request.steer_rate_limit_radps, max_rate)
                            : max_rate;
    steer_setpoint_rad_ += std::clamp(target - steer_setpoint_rad_, -rate * dt_s, rate * dt_s);
  } else if (request.steer_active) {
    const double torque = std::clamp(request.steer_torque_norm, -1.0, 1.0);
    steer_setpoint_rad_ += torque * params_.steer_torque_gain_radps * dt_s;
  }
  // The driver always has the last word on the wheel.
  steer_setpoint_rad_ += driver.steer_torque_nm * kDriverSteerRadpsPerNm * dt_s;
  steer_setpoint_rad_ =
      std::clamp(steer_setpoint_rad_, -params_.max_steer_rad, params_.max_steer_rad);
  const double before = state_.steer_rad;
  state_.steer_rad = lag(state_.steer_rad, steer_setpoint_rad_, params_.steer_lag_s, dt_s);
  state_.steer_rate_radps = (state_.steer_rad - before) / dt_s;
}

void VehicleModel::update_longitudinal(const ActuatorRequest& request, const DriverInput& driver,
                                       double dt_s) {
  double propulsion_req =
      params_.max_propulsion_accel_mps2 * std::clamp(driver.accel_pedal_pct, 0.0, 100.0) / 100.0;
  double brake_req =
      params_.max_brake_decel_mps2 * std::clamp(driver.brake_pedal_pct, 0.0, 100.0) / 100.0;
  if (request.long_active) {
    propulsion_req = std::max(propulsion_req, std::max(request.accel_mps2, 0.0));
    brake_req += std::max(-request.accel_mps2, 0.0);  // regen/engine braking, then friction
  }
  if (request.brake_active) brake_req += std::max(request.brake_decel_mps2, 0.0);
  if (request.brake_hold && at_standstill()) brake_req = std::max(brake_req, kHoldDecelMps2);
  propulsion_req = std::min(propulsion_req, params_.max_propulsion_accel_mps2);
  brake_req = std::min(brake_req, params_.max_brake_decel_mps2);

  // Powertrain: a pure delay, then a first-order lag.
  propulsion_pipeline_.push_back(propulsion_req);
  const double delayed = propulsion_pipeline_.front();
  propulsion_pipeline_.pop_front();
  state_.propulsion_mps2 = lag(state_.propulsion_mps2, delayed, params_.propulsion_lag_s, dt_s);
  state_.brake_mps2 = lag(state_.brake_mps2, brake_req, params_.brake_lag_s, dt_s);

  const double v = state_.speed_mps;
  if (state_.gear == Gear::kPark) {  // the parking pawl holds the car
    state_.speed_mps = 0.0;
    state_.accel_mps2 = 0.0;
    return;
  }
  const double drive = gear_direction(state_.gear) * state_.propulsion_mps2;
  const double resist = state_.brake_mps2 + params_.resistance_mps2 + params_.drag_per_v2 * v * v;
  double accel = 0.0;
  if (std::abs(v) > 1e-6) {
    accel = drive - sign(v) * resist;
    double next = v + accel * dt_s;
    if (sign(next) != sign(v) && std::abs(drive) <= resist)
      next = 0.0;  // brakes stop, never reverse
    accel = (next - v) / dt_s;
    state_.speed_mps = next;
  } else if (std::abs(drive) > resist) {
    accel = drive - sign(drive) * resist;
    state_.speed_mps = accel * dt_s;
  } else {
    state_.speed_mps = 0.0;
  }
  state_.accel_mps2 = accel;
}

}  // namespace zeus::sim_vehicle
