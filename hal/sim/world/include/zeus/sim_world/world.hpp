// The world over time: the map's static furniture (markings, sign posts, signal poles), static
// obstacles, actors moving on scripted paths, traffic lights cycling, checkerboard targets. A
// World is deterministic: its state at time t depends only on its contents, t, and when each
// trigger fired (which update() records from the ego car's poses).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "zeus/sim_world/map.hpp"
#include "zeus/sim_world/scene.hpp"

namespace zeus::sim_world {

enum class LightColour : std::uint8_t { kDark, kRed, kYellow, kGreen };
// Timed: green, yellow, red from offset_s into the cycle; flashing: lit the first half of each
// second.
LightColour light_colour(const TrafficLightSpec& light, double t_s);

enum class ActorShape : std::uint8_t { kBox, kCylinder };

// Motion along a polyline at a constant speed, from start_s (or from when the ego car first
// comes within trigger_distance_m of the actor, if that is > 0), stopping at the end or
// looping.
struct PathMotion {
  std::vector<Vec2> path;  // one point = standing still
  double speed_mps = 0;
  double start_s = 0;
  double trigger_distance_m = 0;
  bool loop = false;
  double standing_yaw_rad = 0;  // heading when the path is one point
};

struct Actor {
  std::string name;
  ActorShape shape = ActorShape::kBox;
  Vec3 size{4.5, 1.8, 1.5};  // box: length, width, height; cylinder: diameter, -, height
  Material material = materials::kCarPaint;
  PathMotion motion;

  static Actor pedestrian(std::string name, std::vector<Vec2> path, double speed_mps = 1.4);
  static Actor car(std::string name, std::vector<Vec2> path, double speed_mps);
  static Actor deer(std::string name, std::vector<Vec2> path, double speed_mps,
                    double trigger_distance_m);
};

struct ActorState {
  Vec2 position;
  double yaw = 0;
  Vec2 velocity;
};

class World {
 public:
  explicit World(Map map);

  const Map& map() const { return map_; }
  void add_box(const Box& box) { boxes_.push_back(box); }
  void add_cylinder(const Cylinder& cylinder) { cylinders_.push_back(cylinder); }
  void add_board(const Checkerboard& board) { boards_.push_back(board); }
  void add_actor(Actor actor);
  // A parked car: a box standing on the ground at (x, y) with heading yaw.
  void park_car(Vec2 position, double yaw);

  // Records triggers the ego car's pose at time t sets off. Call with increasing t.
  void update(double t_s, const Pose& ego);
  ActorState actor_state(std::size_t index, double t_s) const;
  const std::vector<Actor>& actors() const { return actors_; }
  std::optional<double> triggered_at(std::size_t index) const { return triggered_at_[index]; }

  // Everything the sensors see at time t.
  Scene scene(double t_s) const;

 private:
  Map map_;
  Scene furniture_;  // markings, posts, sign plates, signal poles and housings
  std::vector<Box> boxes_;
  std::vector<Cylinder> cylinders_;
  std::vector<Checkerboard> boards_;
  std::vector<Actor> actors_;
  std::vector<std::optional<double>> triggered_at_;
};

// Pose of the signal lamps of a light: red on top, then yellow, then green, facing traffic.
Vec3 lamp_centre(const TrafficLightSpec& light, LightColour lamp);

}  // namespace zeus::sim_world
