#include "zeus/sim_world/judge.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <type_traits>

namespace zeus::sim_world {
namespace {

constexpr double kWindowS = 0.1;         // acceleration is the speed's change over this window
constexpr double kJunctionRadiusM = 12;  // lanes are not judged this near where roads meet
constexpr double kMovingMps = 0.5;

Vec2 unit_of(double yaw) {
  return {std::cos(yaw), std::sin(yaw)};
}

// Corners of a rectangle centred at c, heading u, half sizes (along, across).
std::array<Vec2, 4> corners(Vec2 c, Vec2 u, Vec2 half) {
  const Vec2 n{-u.y, u.x};
  return {c + u * half.x + n * half.y, c - u * half.x + n * half.y, c - u * half.x - n * half.y,
          c + u * half.x - n * half.y};
}

// Separating-axis test of two rectangles.
bool rectangles_overlap(const std::array<Vec2, 4>& a, const std::array<Vec2, 4>& b) {
  for (const auto* poly : {&a, &b}) {
    for (int i = 0; i < 4; ++i) {
      const Vec2 e = (*poly)[(i + 1) % 4] - (*poly)[i];
      const Vec2 axis{-e.y, e.x};
      double amin = 1e18, amax = -1e18, bmin = 1e18, bmax = -1e18;
      for (const Vec2& p : a)
        amin = std::min(amin, dot(p, axis)), amax = std::max(amax, dot(p, axis));
      for (const Vec2& p : b)
        bmin = std::min(bmin, dot(p, axis)), bmax = std::max(bmax, dot(p, axis));
      if (amax < bmin || bmax < amin) return false;
    }
  }
  return true;
}

bool circle_overlaps(const std::array<Vec2, 4>& rect, Vec2 centre, Vec2 u, Vec2 half_rect,
                     Vec2 rect_centre, double radius) {
  (void)rect;
  const Vec2 d = centre - rect_centre;
  const Vec2 n{-u.y, u.x};
  const double along = std::clamp(dot(d, u), -half_rect.x, half_rect.x);
  const double across = std::clamp(dot(d, n), -half_rect.y, half_rect.y);
  return norm(d - (u * along + n * across)) <= radius;
}

// To 1/per (per = 1000: mm, ms): dividing the rounded integer gives the double nearest the
// decimal, which prints as that decimal.
double round_to(double v, double step) {
  const double per = std::round(1.0 / step);
  const double r = std::round(v * per) / per;
  return r == 0 ? 0.0 : r;  // no "-0"
}

const char* colour_name(LightColour c) {
  switch (c) {
    case LightColour::kDark:
      return "dark";
    case LightColour::kRed:
      return "red";
    case LightColour::kYellow:
      return "yellow";
    case LightColour::kGreen:
      return "green";
  }
  return "?";
}

}  // namespace

Judge::Judge(Map map, const Scenario& scenario)
    : map_(std::move(map)),
      envelope_(scenario.judge),
      zones_(scenario.speed_zones),
      route_(scenario.route),
      stops_(map_.stop_lines.size()) {
  // Where roads meet: a vertex two roads share.
  for (std::size_t i = 0; i < map_.roads.size(); ++i)
    for (std::size_t j = i + 1; j < map_.roads.size(); ++j)
      for (const Vec2& a : map_.roads[i].centre)
        for (const Vec2& b : map_.roads[j].centre)
          if (norm(a - b) < 0.5) junctions_.push_back(a);
  for (std::size_t i = 0; i + 1 < route_.size(); ++i)
    route_length_m_ += norm(route_[i + 1] - route_[i]);
}

void Judge::event(const JudgeSample& s, std::string kind, std::string detail, double value) {
  result_.events.push_back({s.t_s, std::move(kind), std::move(detail), s.position, value});
}

void Judge::observe(const JudgeSample& s) {
  if (started_ && s.t_s <= last_t_s_) return;
  const double dt = started_ ? s.t_s - last_t_s_ : 0.0;
  const Vec2 heading = unit_of(s.yaw);
  const Vec2 front = s.position + heading * envelope_.car_front_m;
  if (!started_) {
    window_t_s_ = s.t_s;
    window_speed_ = s.speed_mps;
    last_position_ = s.position;
    colliding_.assign(s.actors.size(), false);
    not_yielding_.assign(s.actors.size(), false);
    result_.events.reserve(64);
  }
  if (colliding_.size() < s.actors.size()) {
    colliding_.resize(s.actors.size(), false);
    not_yielding_.resize(s.actors.size(), false);
  }
  result_.distance_m += norm(s.position - last_position_);
  last_position_ = s.position;
  result_.max_speed_mps = std::max(result_.max_speed_mps, std::fabs(s.speed_mps));
  judge_lane(s, dt);
  judge_stops(s, front, heading);
  judge_actors(s, heading);
  judge_speed(s, dt);
  judge_dynamics(s);
  if (route_.size() >= 2) {
    const PolylineProjection p = project_onto(route_, s.position);
    if (p.distance_m < 5.0) route_along_m_ = std::max(route_along_m_, p.along_m);
    result_.route_progress =
        route_length_m_ > 0 ? std::min(1.0, route_along_m_ / route_length_m_) : 0;
    if (!result_.route_completed && norm(s.position - route_.back()) < 3.0) {
      result_.route_completed = true;
      result_.route_progress = 1.0;
      event(s, "route_completed", "reached the last waypoint", 0);
    }
  }
  result_.duration_s = started_ ? result_.duration_s + dt : 0.0;
  started_ = true;
  last_t_s_ = s.t_s;
}

void Judge::judge_lane(const JudgeSample& s, double dt) {
  if (std::fabs(s.speed_mps) < kMovingMps) return;
  for (const Vec2& j : junctions_)
    if (norm(s.position - j) < kJunctionRadiusM) return;
  const Vec2 heading = unit_of(s.yaw);
  double best = 1e18, half = envelope_.lane_half_width_m;
  for (const Road& road : map_.roads) {
    for (const Lane& lane : road.lane_centrelines) {
      const PolylineProjection p = project_onto(lane.centre, s.position);
      if (dot(p.tangent, heading) < 0.5 || p.distance_m >= best) continue;
      best = p.distance_m;
      half = lane.width_m > 0 ? lane.width_m / 2 : envelope_.lane_half_width_m;
    }
  }
  if (best > 3 * half) return;  // off the roads (a parking lot): no lane to keep
  if (dt > 0) {
    lane_offset_sq_s_ += best * best * dt;
    result_.lane_offset_judged_s += dt;
    result_.lane_offset_rms_m = std::sqrt(lane_offset_sq_s_ / result_.lane_offset_judged_s);
  }
  result_.lane_offset_max_m = std::max(result_.lane_offset_max_m, best);
  const bool out = best + envelope_.car_half_width_m > half;
  if (out && !out_of_lane_) {
    ++result_.lane_crossings;
    event(s, "lane_crossing", fmt::format("{:.2f} m off the lane centre", best), best);
  }
  if (out) result_.out_of_lane_s += dt;
  out_of_lane_ = out;
}

void Judge::judge_stops(const JudgeSample& s, Vec2 front, Vec2 heading) {
  for (std::size_t i = 0; i < map_.stop_lines.size(); ++i) {
    const StopLine& line = map_.stop_lines[i];
    StopWatch& w = stops_[i];
    const Vec2 ab = line.b - line.a;
    const double length = std::max(norm(ab), 1e-9);
    const double across = dot(front - line.a, ab * (1.0 / length));
    const double before = dot(line.a - front, line.travel);
    const bool in_lanes = across > -0.5 && across < length + 0.5 && dot(heading, line.travel) > 0.7;
    if (!in_lanes || before > envelope_.stop_zone_m || before < -2.0) {
      w = {};
      continue;
    }
    if (!w.approaching && before > 0) w = {true, false, 0, 0, before};
    if (!w.approaching) continue;
    if (std::fabs(s.speed_mps) <= envelope_.stop_speed_mps) {
      if (!w.stopped || before < w.stop_distance_m) w.stop_t_s = s.t_s;
      if (!w.stopped || before < w.stop_distance_m) w.stop_distance_m = before;
      w.stopped = true;
    }
    if (w.last_before_m > 0 && before <= 0) {  // the front bumper crossed the line
      const bool sign = line.control == StopControl::kStopSign;
      StopRecord record{line.node_id, sign ? "stop_sign" : "traffic_light", w.stopped,
                        w.stopped ? w.stop_distance_m : 0.0, w.stopped ? w.stop_t_s : s.t_s};
      if (sign || w.stopped) result_.stops.push_back(record);
      if (sign && w.stopped)
        event(s, "stop",
              fmt::format("stop sign at node {}: stopped {:.2f} m before the line", line.node_id,
                          w.stop_distance_m),
              w.stop_distance_m);
      if (sign && !w.stopped) {
        ++result_.stop_signs_run;
        event(s, "stop_sign_run",
              fmt::format("stop sign at node {} run at {:.1f} m/s", line.node_id, s.speed_mps),
              s.speed_mps);
      }
      if (!sign) {
        for (std::size_t k = 0; k < map_.lights.size() && k < s.lights.size(); ++k) {
          if (map_.lights[k].node_id != line.node_id) continue;
          if (s.lights[k] == LightColour::kRed) {
            ++result_.red_lights_run;
            event(s, "red_light_run",
                  fmt::format("light at node {} crossed on red at {:.1f} m/s", line.node_id,
                              s.speed_mps),
                  s.speed_mps);
          } else {
            event(s, "light_passed",
                  fmt::format("light at node {} crossed on {}", line.node_id,
                              colour_name(s.lights[k])),
                  s.speed_mps);
          }
        }
      }
      w = {};
      continue;
    }
    w.last_before_m = before;
  }
}

void Judge::judge_actors(const JudgeSample& s, Vec2 heading) {
  const double half_length = (envelope_.car_front_m + envelope_.car_rear_m) / 2;
  const Vec2 centre = s.position + heading * (envelope_.car_front_m - half_length);
  const Vec2 car_half{half_length, envelope_.car_half_width_m};
  const auto car = corners(centre, heading, car_half);
  const Vec2 normal{-heading.y, heading.x};
  for (std::size_t i = 0; i < s.actors.size(); ++i) {
    const JudgedActor& a = s.actors[i];
    const bool hit =
        a.round ? circle_overlaps(car, a.position, heading, car_half, centre, a.half_size.x)
                : rectangles_overlap(car, corners(a.position, unit_of(a.yaw), a.half_size));
    if (hit && !colliding_[i]) {
      ++result_.collisions;
      event(s, "collision", fmt::format("with {} at {:.1f} m/s", a.name, s.speed_mps), s.speed_mps);
    }
    colliding_[i] = hit;
    if (a.kind != JudgedKind::kPedestrian) continue;
    // Not yielding: a pedestrian in the car's corridor ahead, nearer than the yield distance,
    // and the car too fast to stop before them at the envelope's deceleration.
    const Vec2 d = a.position - (s.position + heading * envelope_.car_front_m);
    const double ahead = dot(d, heading);
    const double side = std::fabs(dot(d, normal));
    const double stopping = s.speed_mps * s.speed_mps / (2 * envelope_.max_decel_mps2);
    const bool failing = ahead > 0 && ahead < envelope_.yield_distance_m &&
                         side < envelope_.car_half_width_m + 0.8 && s.speed_mps > kMovingMps &&
                         stopping > ahead - 1.0;
    if (failing && !not_yielding_[i]) {
      ++result_.pedestrians_not_yielded;
      event(s, "not_yielded",
            fmt::format("{} {:.1f} m ahead at {:.1f} m/s", a.name, ahead, s.speed_mps), ahead);
    }
    not_yielding_[i] = failing;
  }
}

void Judge::judge_speed(const JudgeSample& s, double dt) {
  double limit = 0;
  for (const SpeedZone& z : zones_)
    if (z.contains(s.position) && (limit == 0 || z.limit_mps < limit)) limit = z.limit_mps;
  if (limit == 0) limit = map_.speed_limit_at(s.position);
  const double over = limit > 0 ? std::fabs(s.speed_mps) - limit : 0.0;
  const bool speeding = over > envelope_.speed_tolerance_mps;
  if (speeding) {
    result_.speeding_s += dt;
    result_.max_over_limit_mps = std::max(result_.max_over_limit_mps, over);
  }
  if (speeding && !speeding_) {
    ++result_.speeding_episodes;
    event(s, "speeding",
          fmt::format("{:.1f} m/s in a {:.1f} m/s ({:.1f} mph) zone", s.speed_mps, limit,
                      limit / 0.44704),
          limit);
  }
  speeding_ = speeding;
}

void Judge::judge_dynamics(const JudgeSample& s) {
  const double lateral = std::fabs(s.speed_mps * s.yaw_rate_radps);
  result_.max_lateral_mps2 = std::max(result_.max_lateral_mps2, lateral);
  const bool over_lateral = lateral > envelope_.max_lateral_accel_mps2;
  if (over_lateral && !over_lateral_) {
    ++result_.lateral_violations;
    event(s, "lateral_accel", fmt::format("{:.2f} m/s^2", lateral), lateral);
  }
  over_lateral_ = over_lateral;
  if (s.t_s - window_t_s_ < kWindowS - 1e-9) return;
  const double accel = (s.speed_mps - window_speed_) / (s.t_s - window_t_s_);
  const double t_mid = (s.t_s + window_t_s_) / 2;
  window_t_s_ = s.t_s;
  window_speed_ = s.speed_mps;
  result_.max_accel_mps2 = std::max(result_.max_accel_mps2, accel);
  result_.max_decel_mps2 = std::max(result_.max_decel_mps2, -accel);
  const bool over_accel = accel > envelope_.max_accel_mps2;
  const bool over_decel = -accel > envelope_.max_decel_mps2;
  if (over_accel && !over_accel_) {
    ++result_.accel_violations;
    event(s, "accel", fmt::format("{:.2f} m/s^2", accel), accel);
  }
  if (over_decel && !over_decel_) {
    ++result_.decel_violations;
    event(s, "decel", fmt::format("{:.2f} m/s^2", -accel), -accel);
  }
  over_accel_ = over_accel;
  over_decel_ = over_decel;
  if (have_accel_) {
    const double jerk = std::fabs(accel - last_accel_) / (t_mid - last_accel_t_s_);
    result_.max_jerk_mps3 = std::max(result_.max_jerk_mps3, jerk);
    const bool over_jerk = jerk > envelope_.max_jerk_mps3;
    if (over_jerk && !over_jerk_) {
      ++result_.jerk_violations;
      event(s, "jerk", fmt::format("{:.2f} m/s^3", jerk), jerk);
    }
    over_jerk_ = over_jerk;
  }
  have_accel_ = true;
  last_accel_ = accel;
  last_accel_t_s_ = t_mid;
}

namespace {

// Every value of a verdict with its JSON key, in the order the JSON lists them: to_json writes
// these lists and judge_from_json reads them back, so the two cannot disagree on a field.
// at(object, key, member): object "" is the top level.
template <class Result, class At>
void verdict_fields(Result& r, At&& at) {
  at("", "duration_s", r.duration_s);
  at("", "distance_m", r.distance_m);
  at("", "route_progress", r.route_progress);
  at("", "route_completed", r.route_completed);
  at("counts", "lane_crossings", r.lane_crossings);
  at("counts", "stop_signs_run", r.stop_signs_run);
  at("counts", "red_lights_run", r.red_lights_run);
  at("counts", "pedestrians_not_yielded", r.pedestrians_not_yielded);
  at("counts", "collisions", r.collisions);
  at("counts", "speeding_episodes", r.speeding_episodes);
  at("counts", "accel_violations", r.accel_violations);
  at("counts", "decel_violations", r.decel_violations);
  at("counts", "jerk_violations", r.jerk_violations);
  at("counts", "lateral_violations", r.lateral_violations);
  at("", "out_of_lane_s", r.out_of_lane_s);
  at("", "speeding_s", r.speeding_s);
  at("lane_offset", "rms_m", r.lane_offset_rms_m);
  at("lane_offset", "max_m", r.lane_offset_max_m);
  at("lane_offset", "judged_s", r.lane_offset_judged_s);
  at("max", "speed_mps", r.max_speed_mps);
  at("max", "over_limit_mps", r.max_over_limit_mps);
  at("max", "accel_mps2", r.max_accel_mps2);
  at("max", "decel_mps2", r.max_decel_mps2);
  at("max", "jerk_mps3", r.max_jerk_mps3);
  at("max", "lateral_mps2", r.max_lateral_mps2);
}

// One entry of "stops" and of "events": at(key, member).
template <class Stop, class At>
void stop_fields(Stop& s, At&& at) {
  at("node", s.node);
  at("control", s.control);
  at("stopped", s.stopped);
  at("distance_m", s.distance_m);
  at("t_s", s.t_s);
}

template <class Event, class At>
void event_fields(Event& e, At&& at) {
  at("t_s", e.t_s);
  at("kind", e.kind);
  at("x", e.position.x);
  at("y", e.position.y);
  at("value", e.value);
  at("detail", e.detail);
}

}  // namespace

std::string to_json(const JudgeResult& r) {
  using nlohmann::ordered_json;
  // Numbers to the millimetre and millisecond, so the same drive is the same text.
  const auto put = [](ordered_json& into, const char* key, const auto& value) {
    if constexpr (std::is_floating_point_v<std::decay_t<decltype(value)>>) {
      into[key] = round_to(value, 0.001);
    } else {
      into[key] = value;
    }
  };
  ordered_json j;
  verdict_fields(r, [&](const char* object, const char* key, const auto& value) {
    put(*object != '\0' ? j[object] : j, key, value);
  });
  for (const char* list : {"stops", "events"}) j[list] = ordered_json::array();
  for (const StopRecord& s : r.stops) {
    ordered_json entry = ordered_json::object();
    stop_fields(s, [&](const char* key, const auto& value) { put(entry, key, value); });
    j["stops"].push_back(std::move(entry));
  }
  for (const JudgeEvent& e : r.events) {
    ordered_json entry = ordered_json::object();
    event_fields(e, [&](const char* key, const auto& value) { put(entry, key, value); });
    j["events"].push_back(std::move(entry));
  }
  return j.dump(2) + "\n";
}

dbc::Result<JudgeResult> judge_from_json(const std::string& text) {
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return dbc::Error{"judge JSON: not a JSON object"};
  JudgeResult r;
  std::string problem;
  // Each field by its path; the first one missing or of another type is the error.
  const auto get = [&]<typename T>(const nlohmann::json& at, const char* key,
                                   const std::string& path, T& out) {
    if (!problem.empty()) return;
    const auto it = at.find(key);
    if (it == at.end()) {
      problem = fmt::format("judge JSON: {}: missing", path);
    } else if ((std::is_same_v<T, bool> && !it->is_boolean()) ||
               (std::is_arithmetic_v<T> && !std::is_same_v<T, bool> && !it->is_number()) ||
               (std::is_same_v<T, std::string> && !it->is_string())) {
      problem = fmt::format("judge JSON: {}: not a {} ({})", path,
                            std::is_same_v<T, bool>          ? "boolean"
                            : std::is_same_v<T, std::string> ? "string"
                                                             : "number",
                            it->dump());
    } else {
      out = it->get<T>();
    }
  };
  const auto object = [&](const char* key) -> const nlohmann::json& {
    if (*key == '\0') return j;
    static const nlohmann::json empty = nlohmann::json::object();
    const auto it = j.find(key);
    if (it != j.end() && it->is_object()) return *it;
    if (problem.empty()) problem = fmt::format("judge JSON: {}: missing or not an object", key);
    return empty;
  };
  verdict_fields(r, [&](const char* in, const char* key, auto& member) {
    get(object(in), key, *in != '\0' ? fmt::format("{}.{}", in, key) : std::string(key), member);
  });
  for (const char* list : {"stops", "events"}) {
    const auto it = j.find(list);
    if (problem.empty() && (it == j.end() || !it->is_array()))
      problem = fmt::format("judge JSON: {}: missing or not a list", list);
  }
  if (!problem.empty()) return dbc::Error{problem};
  for (std::size_t i = 0; i < j["stops"].size(); ++i) {
    StopRecord record;
    stop_fields(record, [&](const char* key, auto& member) {
      get(j["stops"][i], key, fmt::format("stops[{}].{}", i, key), member);
    });
    r.stops.push_back(record);
  }
  for (std::size_t i = 0; i < j["events"].size(); ++i) {
    JudgeEvent event;
    event_fields(event, [&](const char* key, auto& member) {
      get(j["events"][i], key, fmt::format("events[{}].{}", i, key), member);
    });
    r.events.push_back(event);
  }
  if (!problem.empty()) return dbc::Error{problem};
  return r;
}

std::string summary_table(const JudgeResult& r) {
  std::string out = "judge summary\n";
  auto row = [&](const std::string& what, const std::string& value) {
    out += fmt::format("  {:<28} {}\n", what, value);
  };
  row("duration", fmt::format("{:.1f} s", r.duration_s));
  row("distance", fmt::format("{:.1f} m", r.distance_m));
  row("route progress",
      fmt::format("{:.0f} %{}", r.route_progress * 100, r.route_completed ? " (completed)" : ""));
  row("lane-boundary crossings",
      fmt::format("{} ({:.1f} s out of lane)", r.lane_crossings, r.out_of_lane_s));
  row("lane offset", fmt::format("rms {:.3f} m, max {:.3f} m (over {:.1f} s)", r.lane_offset_rms_m,
                                 r.lane_offset_max_m, r.lane_offset_judged_s));
  for (const StopRecord& s : r.stops)
    row(fmt::format("stop at node {} ({})", s.node, s.control),
        s.stopped ? fmt::format("{:.2f} m before the line", s.distance_m) : "not stopped");
  row("stop signs run", std::to_string(r.stop_signs_run));
  row("red lights run", std::to_string(r.red_lights_run));
  row("pedestrians not yielded to", std::to_string(r.pedestrians_not_yielded));
  row("collisions", std::to_string(r.collisions));
  row("speeding", fmt::format("{} episode(s), {:.1f} s, max {:.2f} m/s over", r.speeding_episodes,
                              r.speeding_s, r.max_over_limit_mps));
  row("acceleration over envelope",
      fmt::format("{} (max {:.2f} m/s^2)", r.accel_violations, r.max_accel_mps2));
  row("deceleration over envelope",
      fmt::format("{} (max {:.2f} m/s^2)", r.decel_violations, r.max_decel_mps2));
  row("jerk over envelope",
      fmt::format("{} (max {:.2f} m/s^3)", r.jerk_violations, r.max_jerk_mps3));
  row("lateral accel over envelope",
      fmt::format("{} (max {:.2f} m/s^2)", r.lateral_violations, r.max_lateral_mps2));
  return out;
}

}  // namespace zeus::sim_world
