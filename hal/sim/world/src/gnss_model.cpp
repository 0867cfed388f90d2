#include "zeus/sim_world/gnss_model.hpp"

#include <cmath>
#include <numbers>

#include "splitmix.hpp"

namespace zeus::sim_world {
namespace {

double unit(std::uint64_t bits) {
  return (static_cast<double>(bits >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

}  // namespace

GnssModel::GnssModel(GnssNoise noise, std::uint64_t seed) : noise_(noise), seed_(seed) {}

// Box-Muller on two hashed uniforms: the same (seed, epoch, channel) gives the same value on
// every platform, which std::normal_distribution does not promise.
double GnssModel::gaussian(std::uint64_t epoch_key, int channel) const {
  const std::uint64_t k =
      splitmix(seed_ ^ splitmix(epoch_key * 8 + static_cast<std::uint64_t>(channel)));
  const double u1 = unit(k), u2 = unit(splitmix(k));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

GnssSample GnssModel::epoch(double t_s, bool sky) {
  const auto key = static_cast<std::uint64_t>(std::llround(t_s * 1000.0));
  const double dt = std::max(0.0, t_s - last_t_s_);
  last_t_s_ = t_s;
  // The bias drifts whatever the solution; RTK corrections hide it.
  const double a = std::exp(-dt / noise_.bias_tau_s);
  const double b = std::sqrt(std::max(0.0, 1.0 - a * a));
  bias_ = {bias_.x * a + b * noise_.bias_m.x * gaussian(key, 0),
           bias_.y * a + b * noise_.bias_m.y * gaussian(key, 1)};
  GnssSample out;
  if (!sky) {
    had_sky_ = false;
    out.solution = {gnss_sim::FixKind::kNone, 0, 3, 9.9};
    return out;
  }
  if (!had_sky_) sky_since_s_ = t_s;
  had_sky_ = true;
  const double since = t_s - sky_since_s_;
  double sigma = noise_.rtk_sigma_m, bias_share = 0;
  out.solution = {gnss_sim::FixKind::kRtkFixed, sigma, 16, 0.8};
  if (since < noise_.single_after_outage_s) {
    sigma = noise_.single_sigma_m;
    bias_share = 1;
    out.solution = {gnss_sim::FixKind::kSingle, sigma, 8, 1.6};
  } else if (since < noise_.single_after_outage_s + noise_.float_after_outage_s) {
    sigma = noise_.float_sigma_m;
    bias_share = 0.3;
    out.solution = {gnss_sim::FixKind::kFloat, sigma, 12, 1.0};
  }
  out.error_m = Vec2{sigma * gaussian(key, 2), sigma * gaussian(key, 3)} + bias_ * bias_share;
  return out;
}

}  // namespace zeus::sim_world
