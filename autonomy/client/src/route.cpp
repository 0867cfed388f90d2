#include "zeus/client/route.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "zeus/hal/yaml_reader.hpp"

namespace zeus::client {

namespace {

GeoPoint read_point(hal::YamlMap map, bool with_alt) {
  GeoPoint p;
  map.require("lat");
  map.require("lon");
  map.number("lat", p.lat_deg, -90, 90);
  map.number("lon", p.lon_deg, -180, 180);
  if (with_alt) map.number("alt", p.alt_m, -1000, 10000);
  map.finish();
  return p;
}

}  // namespace

Route::Route(std::vector<GeoPoint> waypoints, std::optional<GeoPoint> origin,
             std::optional<double> speed_mps, std::string source,
             std::optional<std::filesystem::path> map)
    : waypoints_(std::move(waypoints)),
      speed_mps_(speed_mps),
      source_(std::move(source)),
      map_(std::move(map)) {
  const GeoPoint o = origin.value_or(waypoints_.front());
  enu_.Reset(o.lat_deg, o.lon_deg, o.alt_m);
  cumulative_.push_back(0.0);
  for (const auto& w : waypoints_) {
    points_.push_back(to_enu(w));
    if (points_.size() > 1) {
      const auto& a = points_[points_.size() - 2];
      const auto& b = points_.back();
      cumulative_.push_back(cumulative_.back() + std::hypot(b.x - a.x, b.y - a.y));
    }
  }
}

GeoPoint Route::origin() const {
  return {enu_.LatitudeOrigin(), enu_.LongitudeOrigin(), enu_.HeightOrigin()};
}

double Route::start_heading_rad() const {
  return std::atan2(points_[1].y - points_[0].y, points_[1].x - points_[0].x);
}

EnuPoint Route::to_enu(const GeoPoint& p) const {
  // A route is flat: every point is taken at the origin's height, so a waypoint without an
  // altitude (or a fix's altitude error) never bends the horizontal position.
  double x = 0, y = 0, z = 0;
  enu_.Forward(p.lat_deg, p.lon_deg, enu_.HeightOrigin(), x, y, z);
  return {x, y};
}

GeoPoint Route::to_geo(EnuPoint p) const {
  GeoPoint g;
  enu_.Reverse(p.x, p.y, 0.0, g.lat_deg, g.lon_deg, g.alt_m);
  return g;
}

RoutePlace Route::locate(EnuPoint p, double from_m) const {
  RoutePlace best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
    if (cumulative_[i + 1] < from_m) continue;
    const auto& a = points_[i];
    const auto& b = points_[i + 1];
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len = std::hypot(dx, dy);
    if (len <= 0) continue;
    double t = ((p.x - a.x) * dx + (p.y - a.y) * dy) / (len * len);
    const double t_min = std::max(0.0, (from_m - cumulative_[i]) / len);
    t = std::clamp(t, std::min(t_min, 1.0), 1.0);
    const double qx = a.x + t * dx, qy = a.y + t * dy;
    const double d2 = (p.x - qx) * (p.x - qx) + (p.y - qy) * (p.y - qy);
    if (d2 < best_d2) {
      best_d2 = d2;
      best.along_m = cumulative_[i] + t * len;
      const double cross = dx * (p.y - a.y) - dy * (p.x - a.x);
      best.offset_m = std::copysign(std::sqrt(d2), cross);
      best.heading_rad = std::atan2(dy, dx);
    }
  }
  return best;
}

EnuPoint Route::at(double along_m) const {
  along_m = std::clamp(along_m, 0.0, length_m());
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), along_m);
  const std::size_t i = std::min<std::size_t>(
      static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - cumulative_.begin() - 1, 0)),
      points_.size() - 2);
  const double len = cumulative_[i + 1] - cumulative_[i];
  const double t = len > 0 ? (along_m - cumulative_[i]) / len : 0.0;
  return {points_[i].x + t * (points_[i + 1].x - points_[i].x),
          points_[i].y + t * (points_[i + 1].y - points_[i].y)};
}

Route parse_route(const std::string& text, const std::string& file) {
  hal::YamlMap root(file, hal::parse_yaml(text, file), "");
  root.require("route", "the waypoints to drive");
  auto list = *root.list("route");
  if (list.size() < 2) list.fail("needs at least two waypoints");
  std::vector<GeoPoint> points;
  for (std::size_t i = 0; i < list.size(); ++i) points.push_back(read_point(list.map(i), false));
  std::optional<GeoPoint> origin;
  if (auto o = root.map("origin")) origin = read_point(*o, true);
  std::optional<double> speed;
  double s = 0;
  if (root.number("speed_mps", s, 0.5, 30)) speed = s;
  std::optional<std::filesystem::path> map;
  std::filesystem::path map_path;
  if (root.path("map", map_path)) map = map_path;
  root.finish();
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (points[i].lat_deg == points[i - 1].lat_deg && points[i].lon_deg == points[i - 1].lon_deg)
      list.fail(i, "the same place as the waypoint before it");
  }
  return Route(std::move(points), origin, speed, file, map);
}

Route load_route(const std::filesystem::path& path) {
  return parse_route(hal::read_config_file(path), path.string());
}

}  // namespace zeus::client
