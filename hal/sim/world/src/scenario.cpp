#include "zeus/sim_world/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "zeus/hal/yaml_reader.hpp"

namespace zeus::sim_world {
namespace {

using hal::YamlList;
using hal::YamlMap;

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kMphToMps = 0.44704;

// [x, y] at `key` of `map`.
std::optional<Vec2> read_xy(YamlMap& map, std::string_view key) {
  auto list = map.list(key);
  if (!list) return std::nullopt;
  if (list->size() != 2) list->fail("expected [x, y] in metres");
  return Vec2{list->number(0), list->number(1)};
}

std::vector<Vec2> read_path(YamlMap& map, std::string_view key) {
  std::vector<Vec2> out;
  auto list = map.list(key);
  if (!list) return out;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const YamlList xy(map.file(), list->node()[i], list->key_path(i));
    if (xy.size() != 2) xy.fail("expected [x, y] in metres");
    out.push_back({xy.number(0), xy.number(1)});
  }
  return out;
}

double read_yaw(YamlMap& map) {
  double deg = 0;
  map.number("yaw_deg", deg, -360, 360);
  return deg * kDegToRad;
}

StartPose read_start(YamlMap m) {
  StartPose s;
  m.require("x");
  m.require("y");
  m.number("x", s.x);
  m.number("y", s.y);
  s.yaw_rad = read_yaw(m);
  m.number("speed_mps", s.speed_mps, 0, 40);
  m.text("gear", s.gear, {"park", "reverse", "neutral", "drive"});
  if (s.gear == "park" && s.speed_mps > 0) m.fail("speed_mps", "a car in park cannot be moving");
  m.finish();
  return s;
}

ActorSpec read_actor(YamlMap m) {
  ActorSpec a;
  std::string kind;
  m.require("kind");
  m.text("kind", kind, {"pedestrian", "deer", "car", "box", "parked_car"});
  m.require("name");
  m.text("name", a.name);
  const bool moving = kind == "pedestrian" || kind == "deer" || kind == "car";
  if (moving) {
    a.kind = kind == "pedestrian" ? ActorKind::kPedestrian
             : kind == "deer"     ? ActorKind::kDeer
                                  : ActorKind::kCar;
    m.require("path", "an actor that moves needs a path (one point: standing still)");
    a.path = read_path(m, "path");
    if (a.path.empty()) m.fail("path", "needs at least one point");
    a.speed_mps = a.kind == ActorKind::kPedestrian ? 1.4 : a.kind == ActorKind::kDeer ? 6.0 : 8.0;
    m.number("speed_mps", a.speed_mps, 0, 40);
    m.number("start_s", a.start_s, 0);
    m.number("trigger_distance_m", a.trigger_distance_m, 0, 500);
    if (a.kind == ActorKind::kDeer && a.trigger_distance_m == 0) a.trigger_distance_m = 10;
    m.flag("loop", a.loop);
  } else {
    a.kind = kind == "box" ? ActorKind::kBox : ActorKind::kParkedCar;
    m.require("position");
    a.position = *read_xy(m, "position");
    a.yaw_rad = read_yaw(m);
    if (a.kind == ActorKind::kBox) {
      if (auto size = m.list("size")) {
        if (size->size() != 3) size->fail("expected [length, width, height] in metres");
        a.size = {size->number(0, 0.05, 50), size->number(1, 0.05, 50), size->number(2, 0.05, 20)};
      }
    }
  }
  m.finish();
  return a;
}

LightOverride read_light(YamlMap m) {
  LightOverride l;
  m.require("node");
  m.integer("node", l.node);
  double v = 0;
  if (m.number("green_s", v, 0.1, 600)) l.green_s = v;
  if (m.number("yellow_s", v, 0.1, 60)) l.yellow_s = v;
  if (m.number("red_s", v, 0.1, 600)) l.red_s = v;
  if (m.number("offset_s", v, 0, 3600)) l.offset_s = v;
  std::string mode;
  if (m.text("mode", mode, {"timed", "flashing_yellow", "flashing_red", "off"})) {
    l.mode = mode == "timed"             ? LightMode::kTimed
             : mode == "flashing_yellow" ? LightMode::kFlashingYellow
             : mode == "flashing_red"    ? LightMode::kFlashingRed
                                         : LightMode::kOff;
  }
  m.finish();
  return l;
}

SpeedZone read_zone(YamlMap m) {
  SpeedZone z;
  m.require("from");
  m.require("to");
  z.from = *read_xy(m, "from");
  z.to = *read_xy(m, "to");
  double mph = 0, kmh = 0, mps = 0;
  const bool by_mph = m.number("limit_mph", mph, 1, 200);
  const bool by_kmh = m.number("limit_kmh", kmh, 1, 300);
  const bool by_mps = m.number("limit_mps", mps, 0.5, 90);
  if (int(by_mph) + int(by_kmh) + int(by_mps) != 1)
    m.fail("limit_mph", "give exactly one of limit_mph, limit_kmh, limit_mps");
  z.limit_mps = by_mph ? mph * kMphToMps : by_kmh ? kmh / 3.6 : mps;
  m.finish();
  return z;
}

SensorNoise read_noise(YamlMap m) {
  SensorNoise n;
  m.number("lidar_range_sigma_m", n.lidar_range_sigma_m, 0, 1);
  m.number("lidar_dropout", n.lidar_dropout, 0, 1);
  m.number("camera_sigma", n.camera_sigma, 0, 100);
  if (auto g = m.map("gnss")) {
    g->number("rtk_sigma_m", n.gnss.rtk_sigma_m, 0, 1);
    g->number("float_sigma_m", n.gnss.float_sigma_m, 0, 10);
    g->number("single_sigma_m", n.gnss.single_sigma_m, 0, 50);
    if (auto b = read_xy(*g, "bias_m")) n.gnss.bias_m = *b;
    g->number("bias_tau_s", n.gnss.bias_tau_s, 1, 1e6);
    g->number("float_after_outage_s", n.gnss.float_after_outage_s, 0, 600);
    g->number("single_after_outage_s", n.gnss.single_after_outage_s, 0, 600);
    g->finish();
  }
  m.finish();
  return n;
}

JudgeEnvelope read_judge(YamlMap m) {
  JudgeEnvelope j;
  m.number("lane_half_width_m", j.lane_half_width_m, 0.5, 5);
  m.number("car_half_width_m", j.car_half_width_m, 0.3, 2);
  m.number("stop_speed_mps", j.stop_speed_mps, 0, 2);
  m.number("stop_zone_m", j.stop_zone_m, 1, 100);
  m.number("max_accel_mps2", j.max_accel_mps2, 0.1, 20);
  m.number("max_decel_mps2", j.max_decel_mps2, 0.1, 20);
  m.number("max_jerk_mps3", j.max_jerk_mps3, 0.1, 100);
  m.number("max_lateral_accel_mps2", j.max_lateral_accel_mps2, 0.1, 20);
  m.number("speed_tolerance_mps", j.speed_tolerance_mps, 0, 10);
  m.number("yield_distance_m", j.yield_distance_m, 0, 100);
  m.number("car_front_m", j.car_front_m, 0.5, 10);
  m.number("car_rear_m", j.car_rear_m, 0, 5);
  m.finish();
  return j;
}

FaultSpec read_fault(YamlMap m) {
  FaultSpec f;
  m.require("t_s");
  m.number("t_s", f.t_s, 0);
  std::string kind;
  m.require("kind");
  m.text("kind", kind,
         {"sensor_stop", "gnss_outage", "gnss_jump", "can_feedback_stop", "driver_override"});
  m.number("duration_s", f.duration_s, 0);
  if (kind == "sensor_stop") {
    f.kind = FaultKind::kSensorStop;
    m.require("sensor");
    m.text("sensor", f.sensor, {"lidar", "camera", "gnss"});
  } else if (kind == "gnss_outage") {
    f.kind = FaultKind::kGnssOutage;
  } else if (kind == "gnss_jump") {
    f.kind = FaultKind::kGnssJump;
    m.require("offset_m");
    f.offset_m = *read_xy(m, "offset_m");
  } else if (kind == "can_feedback_stop") {
    f.kind = FaultKind::kCanFeedbackStop;
  } else {
    f.kind = FaultKind::kDriverOverride;
    m.number("steer_torque_nm", f.steer_torque_nm, -20, 20);
    m.number("accel_pedal_pct", f.accel_pedal_pct, 0, 100);
    m.number("brake_pedal_pct", f.brake_pedal_pct, 0, 100);
  }
  m.finish();
  return f;
}

}  // namespace

const char* to_string(FaultKind kind) {
  switch (kind) {
    case FaultKind::kSensorStop:
      return "sensor_stop";
    case FaultKind::kGnssOutage:
      return "gnss_outage";
    case FaultKind::kGnssJump:
      return "gnss_jump";
    case FaultKind::kCanFeedbackStop:
      return "can_feedback_stop";
    case FaultKind::kDriverOverride:
      return "driver_override";
  }
  return "?";
}

bool SpeedZone::contains(Vec2 p) const {
  return p.x >= std::min(from.x, to.x) && p.x <= std::max(from.x, to.x) &&
         p.y >= std::min(from.y, to.y) && p.y <= std::max(from.y, to.y);
}

Scenario parse_scenario(const std::string& yaml, const std::filesystem::path& file) {
  const std::string name = file.string();
  YamlMap root(name, hal::parse_yaml(yaml, name), "");
  Scenario s;
  s.file = file;
  root.require("map");
  root.path("map", s.map_path);
  std::filesystem::path rig;
  if (root.path("rig", rig)) s.rig_path = rig;
  root.integer("seed", s.seed, 0, std::numeric_limits<std::int64_t>::max());
  root.require("start");
  s.start = read_start(*root.map("start"));
  s.route = read_path(root, "route");
  if (auto list = root.list("actors")) {
    for (std::size_t i = 0; i < list->size(); ++i) {
      s.actors.push_back(read_actor(list->map(i)));
      for (std::size_t j = 0; j + 1 < s.actors.size(); ++j)
        if (s.actors[j].name == s.actors.back().name)
          list->map(i).fail("name", "two actors with this name");
    }
  }
  if (auto list = root.list("lights"))
    for (std::size_t i = 0; i < list->size(); ++i) s.lights.push_back(read_light(list->map(i)));
  if (auto list = root.list("speed_zones"))
    for (std::size_t i = 0; i < list->size(); ++i) s.speed_zones.push_back(read_zone(list->map(i)));
  if (auto m = root.map("noise")) s.noise = read_noise(*m);
  if (auto m = root.map("judge")) s.judge = read_judge(*m);
  if (auto list = root.list("faults"))
    for (std::size_t i = 0; i < list->size(); ++i) s.faults.push_back(read_fault(list->map(i)));
  root.finish();
  return s;
}

Scenario load_scenario(const std::filesystem::path& path) {
  return parse_scenario(hal::read_config_file(path), path);
}

Map scenario_map(const Scenario& scenario) {
  Map map = load_map(scenario.map_path);
  for (const LightOverride& o : scenario.lights) {
    auto it = std::find_if(map.lights.begin(), map.lights.end(),
                           [&](const TrafficLightSpec& l) { return l.node_id == o.node; });
    if (it == map.lights.end()) {
      throw MapError(scenario.file.string() + ": lights: node " + std::to_string(o.node) +
                     " is not a traffic_signals node of " + scenario.map_path.string());
    }
    if (o.green_s) it->green_s = *o.green_s;
    if (o.yellow_s) it->yellow_s = *o.yellow_s;
    if (o.red_s) it->red_s = *o.red_s;
    if (o.offset_s) it->offset_s = *o.offset_s;
    if (o.mode) it->mode = *o.mode;
  }
  return map;
}

World build_world(const Scenario& scenario, Map map) {
  World world(std::move(map));
  for (const ActorSpec& a : scenario.actors) {
    switch (a.kind) {
      case ActorKind::kPedestrian: {
        Actor actor = Actor::pedestrian(a.name, a.path, a.speed_mps);
        actor.motion.start_s = a.start_s;
        actor.motion.trigger_distance_m = a.trigger_distance_m;
        actor.motion.loop = a.loop;
        world.add_actor(std::move(actor));
        break;
      }
      case ActorKind::kDeer: {
        Actor actor = Actor::deer(a.name, a.path, a.speed_mps, a.trigger_distance_m);
        actor.motion.start_s = a.start_s;
        actor.motion.loop = a.loop;
        world.add_actor(std::move(actor));
        break;
      }
      case ActorKind::kCar: {
        Actor actor = Actor::car(a.name, a.path, a.speed_mps);
        actor.motion.start_s = a.start_s;
        actor.motion.trigger_distance_m = a.trigger_distance_m;
        actor.motion.loop = a.loop;
        world.add_actor(std::move(actor));
        break;
      }
      case ActorKind::kBox: {
        Actor actor;
        actor.name = a.name;
        actor.shape = ActorShape::kBox;
        actor.size = a.size;
        actor.material = materials::kConcrete;
        actor.motion.path = {a.position};
        actor.motion.standing_yaw_rad = a.yaw_rad;
        world.add_actor(std::move(actor));
        break;
      }
      case ActorKind::kParkedCar: {
        Actor actor = Actor::car(a.name, {a.position}, 0);
        actor.motion.standing_yaw_rad = a.yaw_rad;
        world.add_actor(std::move(actor));
        break;
      }
    }
  }
  return world;
}

double speed_limit_at(const Scenario& scenario, const Map& map, Vec2 p) {
  double limit = 0;
  for (const SpeedZone& z : scenario.speed_zones)
    if (z.contains(p) && (limit == 0 || z.limit_mps < limit)) limit = z.limit_mps;
  return limit > 0 ? limit : map.speed_limit_at(p);
}

}  // namespace zeus::sim_world
