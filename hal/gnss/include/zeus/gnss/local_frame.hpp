// Geodetic <-> local East-North-Up around a configured origin (GeographicLib LocalCartesian,
// exact on the WGS84 ellipsoid), with a constant position bias removed. The bias is what the
// GNSS reads minus where the map says the antenna is; the Zeus paper measured
// 0.70 m E, 0.90 m N, 1.20 m U between its receiver and its map.
#pragma once

#include <array>
#include <memory>

namespace zeus::gnss {

struct LocalFrameConfig {
  double origin_lat_deg = 0.0;
  double origin_lon_deg = 0.0;
  double origin_alt_hae_m = 0.0;              // above the ellipsoid
  std::array<double, 3> bias_enu_m{0, 0, 0};  // GNSS minus map, subtracted from every fix
};

struct Enu {
  double east_m = 0;
  double north_m = 0;
  double up_m = 0;
};

class LocalFrame {
 public:
  // Throws std::invalid_argument naming the bad field (lat outside [-90, 90], NaN, ...).
  explicit LocalFrame(const LocalFrameConfig& config);
  ~LocalFrame();
  LocalFrame(LocalFrame&&) noexcept;
  LocalFrame& operator=(LocalFrame&&) noexcept;

  // Bias-corrected local position of a geodetic point (altitude above the ellipsoid).
  Enu to_enu(double lat_deg, double lon_deg, double alt_hae_m) const;
  // Inverse: the geodetic point a receiver would report for this map position (bias added).
  std::array<double, 3> to_geodetic(const Enu& enu) const;
  const LocalFrameConfig& config() const { return config_; }

 private:
  struct Impl;
  LocalFrameConfig config_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace zeus::gnss
