// Where the car is, in the map's ENU frame: the rear axle's position and the heading. GNSS fixes
// (already in ENU, the per-map bias removed by gnss::LocalFrame) correct a dead-reckoned estimate
// that the vehicle's speed and steering angle carry between fixes (the kinematic bicycle with
// the car's understeer); the GNSS velocity's course corrects the heading while moving. The
// estimate knows its own health: a fix that lands too far from the prediction is refused as a
// jump (a few in a row make the estimate unusable until a fix agrees again, against the gate
// of the first refusal: a jumped GNSS is never followed), and fixes or
// odometry that stop coming make it stale. Time is an input (seconds, any epoch).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

namespace zeus::reference {

struct LocaliserConfig {
  double wheelbase_m = 2.7;
  double characteristic_speed_mps = 20.0;  // understeer: yaw gain halves at this speed
  double antenna_forward_m = 1.0;          // antenna ahead of the rear axle
  double antenna_left_m = 0.0;
  double process_noise_m2ps = 0.02;  // position variance growth per second of travel
  double jump_m = 1.0;               // an innovation beyond max(this, 6 sigma) is a jump
  int jumps_to_fail = 3;             // refused fixes in a row that make the estimate bad
  double gnss_timeout_s = 0.5;       // no usable fix this long: stale
  double odometry_timeout_s = 0.3;
  double course_gain = 0.15;  // per fix, of the course-heading difference
  double course_min_speed_mps = 2.0;
};

struct Pose2 {
  double x = 0, y = 0, heading = 0;
};

struct LocaliserHealth {
  bool ok = false;
  std::string problem;  // empty when ok
};

class Localiser {
 public:
  Localiser(LocaliserConfig config, Pose2 initial);

  // Odometry: speed (m/s) and road-wheel angle (rad) at time t.
  void odometry(double t, double speed_mps, double steer_rad);
  // A GNSS fix of the antenna in ENU with its horizontal sigma; false if refused as a jump.
  bool fix(double t, const Eigen::Vector2d& antenna_enu, double sigma_m);
  // The GNSS velocity (ENU, m/s) at time t.
  void velocity(double t, const Eigen::Vector2d& velocity_enu);

  // The estimate carried forward to time t.
  Pose2 pose(double t) const;
  double speed() const { return speed_; }
  double yaw_rate() const { return yaw_rate_; }
  // gnss_timeout_s: instead of the configured one (where the map says there is no sky).
  LocaliserHealth health(double t, std::optional<double> gnss_timeout_s = std::nullopt) const;
  int fixes_used() const { return fixes_used_; }
  int jumps() const { return jumps_total_; }
  double last_jump_m() const { return last_jump_m_; }

 private:
  void advance(double t);

  LocaliserConfig config_;
  Pose2 pose_;
  double t_ = 0;
  bool started_ = false;
  double variance_m2_ = 1.0;
  double speed_ = 0, steer_ = 0, yaw_rate_ = 0;
  std::optional<double> last_fix_t_, last_odometry_t_;
  int fixes_used_ = 0, jumps_in_row_ = 0, jumps_total_ = 0;
  double last_jump_m_ = 0;
  double jump_gate_m_ = 0;  // the gate of the refusals in a row (frozen at the first)
};

}  // namespace zeus::reference
