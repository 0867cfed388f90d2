// Polyline helpers and the Map's point queries.
#include <algorithm>
#include <cmath>
#include <limits>

#include "zeus/sim_world/map.hpp"

namespace zeus::sim_world {

PolylineProjection project_onto(const std::vector<Vec2>& line, Vec2 p) {
  PolylineProjection best{std::numeric_limits<double>::infinity(), 0, {1, 0}};
  double walked = 0;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Vec2 d = line[i + 1] - line[i];
    const double length = norm(d);
    if (length <= 0) continue;
    const double s = std::clamp(dot(p - line[i], d) / (length * length), 0.0, 1.0);
    const double distance = norm(p - (line[i] + d * s));
    if (distance < best.distance_m) best = {distance, walked + s * length, d * (1.0 / length)};
    walked += length;
  }
  return best;
}

std::vector<Vec2> offset_polyline(const std::vector<Vec2>& line, double offset_m) {
  // Each vertex moves along the bisector of its two segments' left normals, scaled so both
  // segments end up exactly offset_m away (a mitre join, capped for hairpins).
  std::vector<Vec2> out;
  out.reserve(line.size());
  auto left_normal = [&](std::size_t i) {
    const Vec2 d = line[i + 1] - line[i];
    const double length = std::max(norm(d), 1e-9);
    return Vec2{-d.y / length, d.x / length};
  };
  for (std::size_t i = 0; i < line.size(); ++i) {
    Vec2 n;
    if (line.size() < 2) {
      n = {0, 0};
    } else if (i == 0) {
      n = left_normal(0);
    } else if (i + 1 == line.size()) {
      n = left_normal(i - 1);
    } else {
      const Vec2 a = left_normal(i - 1), b = left_normal(i);
      const Vec2 sum = a + b;
      const double cos_half = std::max(norm(sum) / 2.0, 0.25);
      n = sum * (1.0 / (norm(sum) > 1e-9 ? norm(sum) : 1.0) / cos_half);
    }
    out.push_back(line[i] + n * offset_m);
  }
  return out;
}

const Road* Map::road(std::int64_t id) const {
  for (const Road& r : roads)
    if (r.id == id) return &r;
  return nullptr;
}

const Road* Map::road_at(Vec2 p) const {
  const Road* best = nullptr;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const Road& r : roads) {
    const double d = project_onto(r.centre, p).distance_m;
    if (d <= r.width_m / 2 && d < best_distance) {
      best = &r;
      best_distance = d;
    }
  }
  return best;
}

double Map::speed_limit_at(Vec2 p) const {
  const Road* r = road_at(p);
  return r ? r->speed_limit_mps : 0.0;
}

bool Map::in_tunnel(Vec2 p) const {
  const Road* r = road_at(p);
  return r && r->tunnel;
}

}  // namespace zeus::sim_world
