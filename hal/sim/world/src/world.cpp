#include "zeus/sim_world/world.hpp"

#include <algorithm>
#include <cmath>

namespace zeus::sim_world {
namespace {

constexpr double kLineWidth = 0.15;
constexpr double kStopLineWidth = 0.4;
constexpr double kPoleHeight = 3.2;  // signal head bottom
constexpr double kLampSpacing = 0.3;

Marking strip(Vec2 a, Vec2 b, double width, Material material) {
  const Vec2 d = b - a;
  const double length = std::max(norm(d), 1e-9);
  const Vec2 n = Vec2{-d.y / length, d.x / length} * (width / 2);
  return {{a - n, b - n, b + n, a + n}, material};
}

// Strips along a polyline, every segment or dashed (3 m paint, 6 m gap).
void paint_line(std::vector<Marking>& out, const std::vector<Vec2>& line, double width,
                Material material, bool dashed) {
  double walked = 0;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Vec2 d = line[i + 1] - line[i];
    const double length = norm(d);
    if (!dashed) {
      out.push_back(strip(line[i], line[i + 1], width, material));
      continue;
    }
    for (double s = std::fmod(9.0 - std::fmod(walked, 9.0), 9.0); s < length; s += 9.0) {
      const double e = std::min(s + 3.0, length);
      out.push_back(strip(line[i] + d * (s / length), line[i] + d * (e / length), width, material));
    }
    walked += length;
  }
}

void add_furniture(const Map& map, Scene& scene) {
  for (const Road& road : map.roads) {
    paint_line(scene.markings, offset_polyline(road.centre, road.width_m / 2 - 0.2), kLineWidth,
               materials::kWhitePaint, false);
    paint_line(scene.markings, offset_polyline(road.centre, -road.width_m / 2 + 0.2), kLineWidth,
               materials::kWhitePaint, false);
    if (!road.oneway)
      paint_line(scene.markings, road.centre, kLineWidth, materials::kYellowPaint, false);
    // Lane dividers within a direction.
    for (const Lane& lane : road.lane_centrelines)
      if (lane.index > 0)
        paint_line(scene.markings, offset_polyline(lane.centre, -lane.width_m / 2), kLineWidth,
                   materials::kWhitePaint, true);
  }
  for (const StopLine& line : map.stop_lines) {
    // The stop line's near edge is at the node; it extends back against the traffic.
    const Vec2 back = line.travel * (-kStopLineWidth / 2);
    scene.markings.push_back(
        strip(line.a + back, line.b + back, kStopLineWidth, materials::kWhitePaint));
  }
  for (const Crosswalk& c : map.crosswalks) {
    // Zebra bars 0.5 m wide, 0.5 m apart, running along the road.
    const Vec2 across{-c.along.y, c.along.x};
    for (double s = -c.length_m / 2 + 0.25; s < c.length_m / 2; s += 1.0) {
      const Vec2 mid = c.centre + across * s;
      scene.markings.push_back(strip(mid - c.along * (c.width_m / 2),
                                     mid + c.along * (c.width_m / 2), 0.5, materials::kWhitePaint));
    }
  }
  for (const StopSign& sign : map.stop_signs) {
    scene.cylinders.push_back({sign.position, 0.04, 0, 2.1, materials::kMetal});
    Box plate;
    plate.pose =
        Pose::from_xyz_rpy({sign.position.x, sign.position.y, 2.1 + 0.38}, 0, 0, sign.facing_yaw);
    plate.half_extent = {0.01, 0.38, 0.38};
    plate.material = materials::kSignRed;
    scene.boxes.push_back(plate);
  }
  for (const TrafficLightSpec& light : map.lights) {
    scene.cylinders.push_back({light.position, 0.08, 0, kPoleHeight, materials::kMetal});
    Box housing;
    housing.pose =
        Pose::from_xyz_rpy({light.position.x, light.position.y, kPoleHeight + 1.5 * kLampSpacing},
                           0, 0, light.facing_yaw);
    housing.half_extent = {0.15, 0.17, 1.5 * kLampSpacing};
    housing.material = materials::kMetal;
    scene.boxes.push_back(housing);
  }
}

double path_length(const std::vector<Vec2>& path) {
  double length = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) length += norm(path[i + 1] - path[i]);
  return length;
}

}  // namespace

LightColour light_colour(const TrafficLightSpec& light, double t_s) {
  const bool lit_half = std::fmod(std::fmod(t_s, 1.0) + 1.0, 1.0) < 0.5;
  switch (light.mode) {
    case LightMode::kOff:
      return LightColour::kDark;
    case LightMode::kFlashingRed:
      return lit_half ? LightColour::kRed : LightColour::kDark;
    case LightMode::kFlashingYellow:
      return lit_half ? LightColour::kYellow : LightColour::kDark;
    case LightMode::kTimed:
      break;
  }
  const double cycle = light.green_s + light.yellow_s + light.red_s;
  const double phase = std::fmod(std::fmod(t_s + light.offset_s, cycle) + cycle, cycle);
  if (phase < light.green_s) return LightColour::kGreen;
  if (phase < light.green_s + light.yellow_s) return LightColour::kYellow;
  return LightColour::kRed;
}

Vec3 lamp_centre(const TrafficLightSpec& light, LightColour lamp) {
  const int slot = lamp == LightColour::kGreen ? 0 : lamp == LightColour::kYellow ? 1 : 2;
  const Vec2 face{std::cos(light.facing_yaw), std::sin(light.facing_yaw)};
  return {light.position.x + face.x * 0.16, light.position.y + face.y * 0.16,
          kPoleHeight + kLampSpacing * (slot + 0.5)};
}

Actor Actor::pedestrian(std::string name, std::vector<Vec2> path, double speed_mps) {
  return {std::move(name),
          ActorShape::kCylinder,
          {0.5, 0.5, 1.75},
          materials::kClothing,
          {std::move(path), speed_mps, 0, 0, false, 0}};
}
Actor Actor::car(std::string name, std::vector<Vec2> path, double speed_mps) {
  return {std::move(name),
          ActorShape::kBox,
          {4.5, 1.8, 1.5},
          materials::kCarPaint,
          {std::move(path), speed_mps, 0, 0, false, 0}};
}
Actor Actor::deer(std::string name, std::vector<Vec2> path, double speed_mps,
                  double trigger_distance_m) {
  return {std::move(name),
          ActorShape::kBox,
          {1.6, 0.4, 1.3},
          materials::kFur,
          {std::move(path), speed_mps, 0, trigger_distance_m, false, 0}};
}

World::World(Map map) : map_(std::move(map)) {
  add_furniture(map_, furniture_);
}

void World::add_actor(Actor actor) {
  actors_.push_back(std::move(actor));
  triggered_at_.emplace_back();
}

void World::park_car(Vec2 position, double yaw) {
  Box car;
  car.pose = Pose::from_xyz_rpy({position.x, position.y, 0.75}, 0, 0, yaw);
  car.half_extent = {2.25, 0.9, 0.75};
  car.material = materials::kCarPaint;
  boxes_.push_back(car);
}

void World::update(double t_s, const Pose& ego) {
  for (std::size_t i = 0; i < actors_.size(); ++i) {
    const PathMotion& m = actors_[i].motion;
    if (m.trigger_distance_m <= 0 || triggered_at_[i]) continue;
    const ActorState s = actor_state(i, t_s);
    if (norm(s.position - Vec2{ego.t.x, ego.t.y}) <= m.trigger_distance_m) triggered_at_[i] = t_s;
  }
}

ActorState World::actor_state(std::size_t index, double t_s) const {
  const PathMotion& m = actors_[index].motion;
  ActorState state;
  if (m.path.empty()) return state;
  state.position = m.path.front();
  state.yaw = m.standing_yaw_rad;
  if (m.path.size() >= 2) {
    const Vec2 d = m.path[1] - m.path[0];
    state.yaw = std::atan2(d.y, d.x);
  }
  double start = m.start_s;
  if (m.trigger_distance_m > 0) {
    if (!triggered_at_[index]) return state;
    start = *triggered_at_[index];
  }
  const double total = path_length(m.path);
  if (t_s <= start || total <= 0) return state;
  double s = m.speed_mps * (t_s - start);
  const bool moving = m.loop || s < total;
  if (m.loop) s = std::fmod(s, total);
  s = std::min(s, total);
  for (std::size_t i = 0; i + 1 < m.path.size(); ++i) {
    const Vec2 d = m.path[i + 1] - m.path[i];
    const double length = norm(d);
    if (length <= 0) continue;
    if (s <= length || i + 2 == m.path.size()) {
      const Vec2 u = d * (1.0 / length);
      state.position = m.path[i] + u * std::min(s, length);
      state.yaw = std::atan2(u.y, u.x);
      state.velocity = moving ? u * m.speed_mps : Vec2{};
      break;
    }
    s -= length;
  }
  return state;
}

Scene World::scene(double t_s) const {
  Scene scene = furniture_;
  scene.boxes.insert(scene.boxes.end(), boxes_.begin(), boxes_.end());
  scene.cylinders.insert(scene.cylinders.end(), cylinders_.begin(), cylinders_.end());
  scene.boards.insert(scene.boards.end(), boards_.begin(), boards_.end());
  for (std::size_t i = 0; i < actors_.size(); ++i) {
    const Actor& a = actors_[i];
    const ActorState s = actor_state(i, t_s);
    if (a.shape == ActorShape::kCylinder) {
      scene.cylinders.push_back({s.position, a.size.x / 2, 0, a.size.z, a.material});
    } else {
      Box box;
      box.pose = Pose::from_xyz_rpy({s.position.x, s.position.y, a.size.z / 2}, 0, 0, s.yaw);
      box.half_extent = a.size * 0.5;
      box.material = a.material;
      scene.boxes.push_back(box);
    }
  }
  for (const TrafficLightSpec& light : map_.lights) {
    const LightColour lit = light_colour(light, t_s);
    for (const LightColour lamp : {LightColour::kRed, LightColour::kYellow, LightColour::kGreen}) {
      const Vec3 c = lamp_centre(light, lamp);
      Box disc;
      disc.pose = Pose::from_xyz_rpy(c, 0, 0, light.facing_yaw);
      disc.half_extent = {0.02, 0.1, 0.1};
      disc.material = lamp != lit                    ? materials::kLampDark
                      : lamp == LightColour::kRed    ? materials::kLampRed
                      : lamp == LightColour::kYellow ? materials::kLampYellow
                                                     : materials::kLampGreen;
      scene.boxes.push_back(disc);
    }
  }
  return scene;
}

}  // namespace zeus::sim_world
