// The simulated car: actuator dynamics and bicycle motion. Pure: the caller passes the actuator
// requests the by-wire ECU derived from CAN, the driver's inputs and the time step.
#pragma once

#include <cstdint>
#include <deque>

#include "zeus/vehicle/gear.hpp"

namespace zeus::sim_vehicle {

// The car's one gear enum (its names: vehicle::to_string, gear_word, parse_gear).
using Gear = vehicle::Gear;

struct VehicleParams {
  double wheelbase_m = 2.7;
  double steer_ratio = 15.0;             // steering-wheel angle / road-wheel angle
  double max_steer_rad = 0.6;            // road-wheel mechanical stop
  double max_steer_rate_radps = 0.8;     // actuator limit, whatever the request asks
  double steer_lag_s = 0.05;             // first-order lag of the steering column
  double steer_torque_gain_radps = 0.5;  // torque mode: rate at full torque request
  double propulsion_delay_s = 0.08;      // pure delay torque/accel request -> wheels
  double propulsion_lag_s = 0.25;        // first-order lag after the delay
  double brake_lag_s = 0.1;
  double max_propulsion_accel_mps2 = 3.0;
  double max_brake_decel_mps2 = 9.0;
  double resistance_mps2 = 0.05;           // rolling resistance, always against motion
  double drag_per_v2 = 0.0004;             // aerodynamic drag coefficient, a = k v^2
  double characteristic_speed_mps = 20.0;  // understeer: yaw gain halves at this speed
  double mass_kg = 1600.0;
  double wheel_radius_m = 0.33;
  double standstill_speed_mps = 0.05;
};

// What the by-wire ECU asks of the actuators at this instant (already decoded, SI units).
struct ActuatorRequest {
  bool steer_active = false;
  bool steer_torque_mode = false;  // false: steer_angle_rad target; true: steer_torque_norm
  double steer_angle_rad = 0.0;
  double steer_rate_limit_radps = 0.0;  // 0 = actuator default
  double steer_torque_norm = 0.0;       // -1..1 of the actuator's full torque
  bool long_active = false;
  double accel_mps2 = 0.0;  // propulsion (>0) or engine/regen braking (<0)
  bool brake_active = false;
  double brake_decel_mps2 = 0.0;  // friction brake, >= 0
  bool brake_hold = false;
  Gear gear_request = Gear::kNone;  // kNone keeps the current gear
};

// The human in the seat (fault injection drives these).
struct DriverInput {
  double steer_torque_nm = 0.0;
  double accel_pedal_pct = 0.0;
  double brake_pedal_pct = 0.0;
};

struct VehicleState {
  std::int64_t stamp_ns = 0;
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
  double speed_mps = 0.0;   // signed, negative in reverse
  double accel_mps2 = 0.0;  // measured longitudinal acceleration
  double yaw_rate_radps = 0.0;
  double steer_rad = 0.0, steer_rate_radps = 0.0;
  double propulsion_mps2 = 0.0;  // delivered by the powertrain (signed along the gear)
  double brake_mps2 = 0.0;       // delivered by the friction brake
  Gear gear = Gear::kPark;
  bool gear_rejected = false;
  int gear_reject_reason = 0;  // 0 none, 1 not at standstill, 2 brake not held
  double distance_m = 0.0;
};

class VehicleModel {
 public:
  explicit VehicleModel(VehicleParams params = {});

  // Advances by dt_s (> 0; split internally into steps of at most 1 ms).
  void step(const ActuatorRequest& request, const DriverInput& driver, double dt_s);

  const VehicleState& state() const { return state_; }
  const VehicleParams& params() const { return params_; }
  bool at_standstill() const;
  void set_state(const VehicleState& state) { state_ = state; }

 private:
  void substep(const ActuatorRequest& request, const DriverInput& driver, double dt_s);
  void update_gear(const ActuatorRequest& request, const DriverInput& driver);
  void update_steering(const ActuatorRequest& request, const DriverInput& driver, double dt_s);
  void update_longitudinal(const ActuatorRequest& request, const DriverInput& driver, double dt_s);

  VehicleParams params_;
  VehicleState state_;
  double steer_setpoint_rad_ = 0.0;
  std::deque<double> propulsion_pipeline_;  // delayed propulsion requests, one per substep
};

}  // namespace zeus::sim_vehicle
