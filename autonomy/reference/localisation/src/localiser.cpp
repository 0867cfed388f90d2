#include "zeus/reference/localisation/localiser.hpp"

#include <fmt/format.h>

#include <cmath>

namespace zeus::reference {
namespace {

double wrap(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

}  // namespace

Localiser::Localiser(LocaliserConfig config, Pose2 initial) : config_(config), pose_(initial) {}

void Localiser::advance(double t) {
  if (!started_) {
    t_ = t, started_ = true;
    return;
  }
  const double dt = t - t_;
  if (dt <= 0) return;
  // Midpoint heading over the step: exact for a constant yaw rate on a straight-ish arc.
  const double yaw_mid = pose_.heading + 0.5 * yaw_rate_ * dt;
  pose_.x += speed_ * std::cos(yaw_mid) * dt;
  pose_.y += speed_ * std::sin(yaw_mid) * dt;
  pose_.heading = wrap(pose_.heading + yaw_rate_ * dt);
  variance_m2_ += config_.process_noise_m2ps * dt * (0.2 + std::abs(speed_));
  t_ = t;
}

void Localiser::odometry(double t, double speed_mps, double steer_rad) {
  advance(t);
  speed_ = speed_mps, steer_ = steer_rad;
  const double ratio = speed_ / config_.characteristic_speed_mps;
  yaw_rate_ = speed_ * std::tan(steer_) / (config_.wheelbase_m * (1.0 + ratio * ratio));
  last_odometry_t_ = t;
}

bool Localiser::fix(double t, const Eigen::Vector2d& antenna_enu, double sigma_m) {
  advance(t);
  const double c = std::cos(pose_.heading), s = std::sin(pose_.heading);
  const Eigen::Vector2d offset{c * config_.antenna_forward_m - s * config_.antenna_left_m,
                               s * config_.antenna_forward_m + c * config_.antenna_left_m};
  const Eigen::Vector2d measured = antenna_enu - offset;
  const Eigen::Vector2d innovation = measured - Eigen::Vector2d{pose_.x, pose_.y};
  const double sigma = std::max(sigma_m, 0.01);
  // While fixes are being refused the gate stays what it was at the first refusal: the
  // dead-reckoned variance grows with every refused fix, and a gate growing with it would
  // let a GNSS that jumped and stayed there back in after a second or two, and the car
  // would be steered onto the jumped position.
  const double gate = jumps_in_row_ > 0
                          ? jump_gate_m_
                          : std::max(config_.jump_m, 6.0 * std::sqrt(sigma * sigma + variance_m2_));
  if (fixes_used_ > 0 && innovation.norm() > gate) {
    if (jumps_in_row_ == 0) jump_gate_m_ = gate;
    ++jumps_in_row_, ++jumps_total_;
    last_jump_m_ = innovation.norm();
    // A run of refused fixes that agree with each other is where the car is, or the GNSS
    // is wrong: either way the estimate cannot be trusted until they agree with it again.
    return false;
  }
  jumps_in_row_ = 0;
  const double gain = fixes_used_ == 0 ? 1.0 : variance_m2_ / (variance_m2_ + sigma * sigma);
  pose_.x += gain * innovation.x();
  pose_.y += gain * innovation.y();
  variance_m2_ *= (1.0 - gain);
  if (fixes_used_ == 0) variance_m2_ = sigma * sigma;
  ++fixes_used_;
  last_fix_t_ = t;
  return true;
}

void Localiser::velocity(double t, const Eigen::Vector2d& v) {
  advance(t);
  if (v.norm() < config_.course_min_speed_mps || speed_ < config_.course_min_speed_mps) return;
  const double course = std::atan2(v.y(), v.x());
  pose_.heading = wrap(pose_.heading + config_.course_gain * wrap(course - pose_.heading));
}

Pose2 Localiser::pose(double t) const {
  Localiser copy = *this;
  copy.advance(t);
  return copy.pose_;
}

LocaliserHealth Localiser::health(double t, std::optional<double> gnss_timeout_s) const {
  if (jumps_in_row_ >= config_.jumps_to_fail)
    return {false, fmt::format("the GNSS jumped: {} fixes in a row {:.2f} m from the estimate "
                               "refused (gate {:.2f} m)",
                               jumps_in_row_, last_jump_m_, jump_gate_m_)};
  if (!last_fix_t_) return {false, "no GNSS fix yet"};
  if (t - *last_fix_t_ > gnss_timeout_s.value_or(config_.gnss_timeout_s))
    return {false, fmt::format("no usable GNSS fix for {:.2f} s", t - *last_fix_t_)};
  if (!last_odometry_t_) return {false, "no vehicle state (odometry) yet"};
  if (t - *last_odometry_t_ > config_.odometry_timeout_s)
    return {false, fmt::format("no vehicle state (odometry) for {:.2f} s", t - *last_odometry_t_)};
  return {true, {}};
}

}  // namespace zeus::reference
