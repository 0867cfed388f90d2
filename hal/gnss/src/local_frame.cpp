#include "zeus/gnss/local_frame.hpp"

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

namespace zeus::gnss {

struct LocalFrame::Impl {
  GeographicLib::LocalCartesian projection;
};

LocalFrame::LocalFrame(const LocalFrameConfig& config) : config_(config) {
  auto check = [](double v, double lo, double hi, const char* name) {
    if (!std::isfinite(v) || v < lo || v > hi) {
      throw std::invalid_argument(std::string("local frame: ") + name + " = " + std::to_string(v) +
                                  " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                  "]");
    }
  };
  check(config.origin_lat_deg, -90, 90, "origin_lat_deg");
  check(config.origin_lon_deg, -180, 180, "origin_lon_deg");
  check(config.origin_alt_hae_m, -1e4, 1e5, "origin_alt_hae_m");
  for (const double b : config.bias_enu_m) check(b, -1e3, 1e3, "bias_enu_m");
  impl_ = std::make_unique<Impl>(Impl{GeographicLib::LocalCartesian(
      config.origin_lat_deg, config.origin_lon_deg, config.origin_alt_hae_m)});
}

LocalFrame::~LocalFrame() = default;
LocalFrame::LocalFrame(LocalFrame&&) noexcept = default;
LocalFrame& LocalFrame::operator=(LocalFrame&&) noexcept = default;

Enu LocalFrame::to_enu(double lat_deg, double lon_deg, double alt_hae_m) const {
  Enu e;
  impl_->projection.Forward(lat_deg, lon_deg, alt_hae_m, e.east_m, e.north_m, e.up_m);
  e.east_m -= config_.bias_enu_m[0];
  e.north_m -= config_.bias_enu_m[1];
  e.up_m -= config_.bias_enu_m[2];
  return e;
}

std::array<double, 3> LocalFrame::to_geodetic(const Enu& enu) const {
  std::array<double, 3> out{};
  impl_->projection.Reverse(enu.east_m + config_.bias_enu_m[0], enu.north_m + config_.bias_enu_m[1],
                            enu.up_m + config_.bias_enu_m[2], out[0], out[1], out[2]);
  return out;
}

}  // namespace zeus::gnss
