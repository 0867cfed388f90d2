// The vehicle envelope. Plain data with its defaults: each scalar's profile key, unit and allowed
// range are in limit_table.hpp; validate() (core.hpp) checks the whole Config before step()
// may use it. The YAML loader lives in daemon/vehicle.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "zeus/safety/actuation.hpp"
#include "zeus/safety/types.hpp"
#include "zeus/vehicle/ecu_defaults.hpp"

namespace zeus::safety {

// One point of the speed-scheduled steering-rate table; linear interpolation in between, the
// end values held beyond the ends.
struct RateBreakpoint {
  double speed_mps = 0.0;
  double max_rate_radps = 0.0;
};

// What the core does while a sensor driver is stale or dead (a degraded one only warns).
enum class HealthReaction : std::uint8_t {
  kIgnore,
  kWarn,      // reported in the outputs, nothing else
  kSlow,      // speed capped at Limits::slow_speed_mps
  kSafeStop,  // ENGAGED -> SAFE_STOP; arming and engaging refused
};
const char* to_string(HealthReaction reaction);
// Inverse of to_string (configuration files spell reactions this way); nullopt if unknown.
std::optional<HealthReaction> parse_health_reaction(std::string_view text);

struct HealthRule {
  std::string sensor;  // zeus::hal::DriverHealth::name, e.g. "gnss"
  HealthReaction reaction = HealthReaction::kWarn;
};

// Torque-steered cars (GM): the EPS takes a torque, not an angle. The core turns the limited
// steering angle into `torque = kp_per_rad * (angle - measured angle)` and limits it the way
// panda limits GM torque: |torque| <= max_torque, reduced by the driver's opposing torque, and
// changed by at most max_rate_up / max_rate_down per torque frame. Units are the actuator's raw
// torque units (GM: LKASteeringCmd counts).
struct SteerTorqueLimits {
  double kp_per_rad = 0.0;            // torque units per rad of angle error
  double max_torque = 0.0;            // |torque| bound
  double max_rate_up = 0.0;           // per torque frame, growing |torque|
  double max_rate_down = 0.0;         // per torque frame, shrinking |torque|
  double driver_allowance = 0.0;      // driver torque (units) tolerated before limiting
  double driver_factor = 1.0;         // torque units removed per unit of driver torque beyond it
  double driver_torque_per_nm = 1.0;  // VehicleReport::driver_torque_nm -> torque units
  // The torque message's cycle (a whole multiple of Config::period_ns): a new torque only on
  // the steps that send a torque frame, so the rate limits hold between frames as panda checks.
  TimeNs frame_period_ns = 0;
};

struct Limits {
  // Geometry for lateral limits: road-wheel angle = steer_angle / steer_ratio,
  // curvature = tan(road-wheel angle) / wheelbase, lateral accel = speed^2 * curvature.
  // steer_angle_* is whatever angle the profile commands (steering wheel or road wheel); set
  // steer_ratio = 1 when the profile commands the road-wheel angle.
  double wheelbase_m = 2.7;
  double steer_ratio = vehicle::kDefaultSteerRatio;

  // Steering.
  double steer_angle_max_rad = 7.85;  // |angle| bound (~450 deg at the wheel)
  std::vector<RateBreakpoint> steer_rate_table = {
      {0.0, 7.0}, {5.0, 4.0}, {15.0, 1.5}, {30.0, 0.6}};  // speed -> max |d angle/dt|
  double lat_accel_max_mps2 = 3.0;                        // ISO 11270 / UN R79, as openpilot uses
  double lat_jerk_max_mps3 = 5.0;

  // Longitudinal.
  double accel_max_mps2 = 2.0;
  double accel_min_mps2 = -3.5;
  double jerk_up_max_mps3 = 2.5;      // how fast accel may rise
  double jerk_down_max_mps3 = 5.0;    // how fast accel may fall (braking harder)
  double speed_max_mps = 30.0;        // at or above: accel capped at 0
  double overspeed_decel_mps2 = 0.5;  // above the cap: accel capped at -this
  double brake_decel_max_mps2 = 4.0;  // explicit friction-brake demand bound
  double brake_rate_max_mps3 = 10.0;  // how fast that demand may change

  // Standstill, gear, safe stop.
  double standstill_speed_mps = 0.1;   // |speed| at or below counts as standstill
  double brake_hold_decel_mps2 = 1.5;  // brake demand that counts as "brake held"
  double safe_stop_decel_mps2 = -2.4;  // target accel of a safe stop (negative)
  double safe_stop_jerk_mps3 = 2.5;    // how fast a safe stop reaches it
  TimeNs park_after_standstill_ns = 2 * kSecond;

  // Watchdogs.
  TimeNs command_timeout_ns = 100 * kMillisecond;  // age > this -> stale -> SAFE_STOP
  int feedback_lag_periods = 10;  // an RX message older than this many periods -> FAULT

  // Driver override thresholds (any one -> STANDBY at once).
  double override_steer_torque_nm = vehicle::kDefaultOverrideSteerTorqueNm;
  double override_brake_pedal = 0.05;  // pedal position 0..1
  double override_accel_pedal = 0.05;  // pedal position 0..1

  // Health reactions, per sensor; sensors not listed are ignored.
  std::vector<HealthRule> health_rules;
  double slow_speed_mps = 5.0;  // speed cap while a `slow` reaction is active

  // How command frames split the longitudinal demand: the powertrain serves accelerations down
  // to this (regen), the friction brake the rest (propulsion_mps2() / friction_brake_mps2()
  // below, which tx_expected() in frame_check.hpp and the safe stop use: one split). The
  // profile's longitudinal.propulsion_min_mps2.
  double propulsion_min_mps2 = -10.0;
  std::optional<SteerTorqueLimits> steer_torque;  // set: the profile steers by torque

  // Cross-checks of what the car says.
  TimeNs ecu_enable_grace_ns = 100 * kMillisecond;  // ECU enable may differ from ours this long
  double plausible_decel_mps2 = 12.0;    // no car slows faster: bounds how fast a speed may fall
  double speed_mismatch_mps = 1.5;       // |vehicle speed - mean wheel speed| tolerated, or ...
  double speed_mismatch_fraction = 0.1;  // ... this fraction of the speed, whichever is larger
  TimeNs speed_mismatch_debounce_ns = 100 * kMillisecond;  // a mismatch this long faults
};

// Pure geometry helpers (also used by clients that think in curvature).
double curvature_from_steer(const Limits& limits, double steer_angle_rad);
double steer_from_curvature(const Limits& limits, double curvature_1pm);
// Max |steer rate| at this speed from the table.
double max_steer_rate_radps(const Limits& limits, double speed_mps);

// How a profile's encoder splits an Actuation between the actuators (one definition, used by
// the encoder and by the core's safe-stop rule): the powertrain takes max(accel,
// propulsion_min); the friction brake max(explicit brake, propulsion_min - accel, 0).
double propulsion_mps2(const Limits& limits, const Actuation& actuation);
double friction_brake_mps2(const Limits& limits, const Actuation& actuation);
// The total deceleration those two command: friction brake - propulsion (> 0 slows the car).
double total_decel_mps2(const Limits& limits, const Actuation& actuation);

}  // namespace zeus::safety
