// A route to drive: lat/lon waypoints read from a YAML file, placed in a local ENU frame (x east,
// y north, metres) with GeographicLib, and the geometry a follower needs along it (nearest
// point, a point some distance ahead, arc length).
//
//   route:                    # at least two waypoints, in driving order
//     - {lat: 43.66236, lon: -79.39689}
//     - {lat: 43.66290, lon: -79.39689}
//   origin: {lat: 43.6629, lon: -79.3957, alt: 76}   # optional: the ENU origin (a map's)
//   speed_mps: 6                                     # optional: the cruise speed
//   map: town.osm        # optional: the map it runs on (relative to this file), for plots
//
// Without `origin` the ENU origin is the first waypoint. An unknown key or a bad value is a
// hal::ConfigError naming file:line:col and the key.
#pragma once

#include <GeographicLib/LocalCartesian.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace zeus::client {

struct GeoPoint {
  double lat_deg = 0, lon_deg = 0, alt_m = 0;
};

struct EnuPoint {
  double x = 0, y = 0;
};

struct RoutePlace {
  double along_m = 0;      // arc length of the nearest point on the route
  double offset_m = 0;     // signed distance from the route, positive = left of it
  double heading_rad = 0;  // direction of the route there (0 = east, counter-clockwise)
};

class Route {
 public:
  Route(std::vector<GeoPoint> waypoints, std::optional<GeoPoint> origin,
        std::optional<double> speed_mps, std::string source,
        std::optional<std::filesystem::path> map = {});

  const std::string& source() const { return source_; }
  const std::vector<GeoPoint>& waypoints() const { return waypoints_; }
  const std::vector<EnuPoint>& points() const { return points_; }
  GeoPoint origin() const;
  std::optional<double> speed_mps() const { return speed_mps_; }
  const std::optional<std::filesystem::path>& map() const { return map_; }
  double length_m() const { return cumulative_.back(); }
  // Heading of the first segment: where a car starting the route points.
  double start_heading_rad() const;

  EnuPoint to_enu(const GeoPoint& p) const;  // horizontal only (at the origin's height)
  GeoPoint to_geo(EnuPoint p) const;
  // The nearest point of the route to p, searched from `from_m` on (a follower's progress only
  // goes forward, so a route crossing itself is followed in order); from_m = 0 searches all.
  RoutePlace locate(EnuPoint p, double from_m = 0) const;
  // The point at arc length s (clamped to the route's ends).
  EnuPoint at(double along_m) const;

 private:
  std::vector<GeoPoint> waypoints_;
  std::vector<EnuPoint> points_;
  std::vector<double> cumulative_;
  std::optional<double> speed_mps_;
  std::string source_;
  std::optional<std::filesystem::path> map_;
  GeographicLib::LocalCartesian enu_;
};

// Reads a route file (format above). Throws hal::ConfigError.
Route load_route(const std::filesystem::path& path);
// The same from text; `file` names it in errors.
Route parse_route(const std::string& text, const std::string& file);

}  // namespace zeus::client
