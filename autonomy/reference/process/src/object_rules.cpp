#include "zeus/reference/process/object_rules.hpp"

#include <cmath>

namespace zeus::reference::process {
namespace {

bool vulnerable(ObjectClass c) {
  return c == ObjectClass::kPedestrian || c == ObjectClass::kAnimal;
}

}  // namespace

ObjectRules::ObjectRules(ObjectRulesConfig config, const Path& path,
                         const std::vector<sim_world::Crosswalk>& crosswalks)
    : config_(config), path_(path) {
  for (const sim_world::Crosswalk& c : crosswalks) {
    const PathProjection at = path.project({c.centre.x, c.centre.y});
    if (std::abs(at.lateral) > c.length_m / 2) continue;  // the path does not cross it
    crosswalks_.push_back({at.s - c.width_m / 2, c});
  }
}

void ObjectRules::apply(const std::vector<SeenObject>& seen, double seen_t,
                        const std::vector<Track>& confirmed, VelocityPlanInput& plan) {
  const ObjectRulesConfig& c = config_;
  const double front_s = plan.s + c.car_front_m;
  near_path_ = 0;
  urgent_ = false;
  auto caution = [&](double s, ObjectClass cls) {
    const double limit = cls == ObjectClass::kAnimal ? c.animal_caution_mps : c.person_caution_mps;
    plan.limits.push_back({s - c.car_front_m - c.caution_before_m, s + 2, limit});
  };

  // This revolution's clusters: what must not wait for a track.
  for (const SeenObject& o : seen) {
    if (o.s < front_s - 1 || o.s > front_s + 50 || o.top < 0.3) continue;
    const double edge = std::abs(o.lateral) - o.half_width;
    if (edge < c.thing_corridor_half_m)
      blocked_until_[std::int64_t(std::lround(o.s))] = {seen_t + 1.0, o.s};
    if (vulnerable(o.object_class) && edge < c.caution_lateral_m) {
      caution(o.s, o.object_class);
      ++near_path_;
    }
  }
  for (auto it = blocked_until_.begin(); it != blocked_until_.end();) {
    if (it->second.first < plan.now || it->second.second < front_s - 1) {
      it = blocked_until_.erase(it);
      continue;
    }
    plan.stops.push_back(
        {-1000 - it->first, StopKind::kStopLine, it->second.second - c.car_front_m - 2.5});
    ++it;
  }

  const int steps = int(std::lround(c.prediction_s / c.prediction_step_s));
  for (const Track& track : confirmed) {
    const Eigen::Vector2d p = track.position().head<2>();
    const PathProjection now_at = path_.project(p);
    const bool person = track.object_class == ObjectClass::kPedestrian;
    const bool weak = vulnerable(track.object_class);
    const bool moving = track.velocity().norm() > c.moving_mps;
    // Who has been on a crosswalk's roadway has crossed (or stepped back) once off it.
    const PathCrosswalk* crosswalk = nullptr;
    bool on_road = false;
    for (const PathCrosswalk& w : crosswalks_) {
      const Eigen::Vector2d d = p - Eigen::Vector2d(w.crosswalk.centre.x, w.crosswalk.centre.y);
      const Eigen::Vector2d along(w.crosswalk.along.x, w.crosswalk.along.y);
      const double a = d.dot(along), across = std::abs(d.x() * along.y() - d.y() * along.x());
      if (std::abs(a) > w.crosswalk.width_m / 2 + c.crosswalk_margin_m ||
          across > w.crosswalk.length_m / 2 + c.crosswalk_margin_m)
        continue;
      crosswalk = &w;
      on_road = across < w.crosswalk.length_m / 2;
      if (on_road && person) on_road_.insert(track.id);
      break;
    }
    if (now_at.s < front_s - 1 || now_at.s > front_s + 60) continue;
    if (weak && std::abs(now_at.lateral) < c.caution_lateral_m)
      caution(now_at.s, track.object_class);

    bool in_path = std::abs(now_at.lateral) < (weak ? c.corridor_half_m : c.thing_corridor_half_m);
    double s_in = now_at.s;
    if (!in_path && weak) {
      for (const auto& q : predict_positions(track, track.time, steps, c.prediction_step_s)) {
        const PathProjection at = path_.project(q.head<2>());
        if (std::abs(at.lateral) < c.corridor_half_m && at.s > front_s) {
          in_path = true, s_in = at.s;
          break;
        }
      }
    }
    auto room_to = [&](double pedestrian_s) {
      return pedestrian_s - c.pedestrian_clearance - plan.s;
    };
    if (in_path) {
      if (!weak) {
        plan.stops.push_back(
            {-std::int64_t(track.id), StopKind::kStopLine, s_in - c.car_front_m - 2.0});
        continue;
      }
      const double s = s_in - c.car_front_m;
      plan.pedestrians.push_back({std::int64_t(track.id), s, moving});
      const double room = room_to(s);
      if (plan.speed > 0.3 &&
          (room <= 0 || plan.speed * plan.speed / (2 * room) > c.comfort_decel + 0.3))
        urgent_ = true;
      continue;
    }
    // A person standing at a crosswalk ahead who has not crossed yet: waiting to cross.
    if (!person || moving || !crosswalk || (!on_road && on_road_.count(track.id))) continue;
    if (crosswalk->s_near < front_s) continue;  // the car is at it already
    const double s = crosswalk->s_near - c.car_front_m;
    const double room = room_to(s);
    // Once braking for them, the car goes on stopping (the room shrinks as it brakes).
    if (!stopping_for_.count(track.id) && plan.speed > 0.1 &&
        (room <= 0 || plan.speed * plan.speed / (2 * room) > c.comfort_decel))
      continue;  // too late to stop comfortably: passed slowly
    stopping_for_.insert(track.id);
    plan.pedestrians.push_back({std::int64_t(track.id), s, false});
  }
}

}  // namespace zeus::reference::process
