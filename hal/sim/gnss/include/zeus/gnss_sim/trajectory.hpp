// Where the simulated antenna is at time t: static, a circle, or waypoints from a CSV file
// (t_s,lat_deg,lon_deg,alt_hae_m; linear between rows, looping).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "zeus/gnss/local_frame.hpp"

namespace zeus::gnss_sim {

struct TrajectoryPoint {
  double lat_deg = 0;
  double lon_deg = 0;
  double alt_hae_m = 0;
  double east_mps = 0;
  double north_mps = 0;
  double up_mps = 0;
  double heading_rad = 0;  // of the vehicle, clockwise from north
  double yaw_rate_radps = 0;
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual TrajectoryPoint at(double t_s) const = 0;
};

struct Origin {
  double lat_deg = 43.6629;  // U of T, Toronto
  double lon_deg = -79.3957;
  double alt_hae_m = 76.0;
};

std::unique_ptr<Trajectory> make_static(const Origin& origin);
std::unique_ptr<Trajectory> make_circle(const Origin& origin, double radius_m, double speed_mps);
// Throws hal::ConfigError naming file:line and field on malformed rows.
std::unique_ptr<Trajectory> make_from_file(const std::string& path);

}  // namespace zeus::gnss_sim
