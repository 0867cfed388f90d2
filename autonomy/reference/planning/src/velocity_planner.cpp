#include "zeus/reference/planning/velocity_planner.hpp"

#include <algorithm>
#include <cmath>

namespace zeus::reference {

const char* to_string(StopKind kind) {
  switch (kind) {
    case StopKind::kStopLine:
      return "stop line";
    case StopKind::kStopSign:
      return "stop sign";
    case StopKind::kRedLight:
      return "red light";
    case StopKind::kPedestrian:
      return "pedestrian";
    case StopKind::kPathEnd:
      return "end of path";
  }
  return "?";
}

bool VelocityPlanner::standing_at(const VelocityPlanInput& in, double target) const {
  return in.speed < config_.standstill_speed && std::abs(target - in.s) < config_.at_stop_distance;
}

VelocityPlan VelocityPlanner::plan(const VelocityPlanInput& in) {
  const VelocityPlannerConfig& c = config_;
  VelocityPlan out;
  // Candidate stops with the point the car should rest at; the nearest active one wins.
  struct Candidate {
    StopPoint stop;
    double target;
  };
  std::vector<Candidate> active;
  active.push_back({{0, StopKind::kPathEnd, in.path_length}, in.path_length});

  for (const StopPoint& stop : in.stops) {
    const double target = stop.s - c.stop_offset;
    if (target < in.s - c.at_stop_distance) continue;  // behind the car: passed
    switch (stop.kind) {
      case StopKind::kStopSign: {
        if (stop_sign_done_[stop.id]) continue;
        if (standing_at(in, target)) {
          const auto [it, first] = stop_sign_arrival_.try_emplace(stop.id, in.now);
          if (in.now - it->second >= c.stop_sign_wait) {
            stop_sign_done_[stop.id] = true;
            continue;
          }
        }
        break;
      }
      case StopKind::kRedLight: {
        // Too close to stop even at max_decel: going on is the safer choice.
        const double room = target - in.s;
        if (room <= 0 ? in.speed > c.standstill_speed
                      : in.speed * in.speed / (2 * room) > c.max_decel) {
          out.skipped.push_back(stop);
          continue;
        }
        break;
      }
      default:
        break;
    }
    active.push_back({stop, target});
  }
  // Passed stop signs are forgotten so a loop through the same sign stops again.
  for (auto it = stop_sign_done_.begin(); it != stop_sign_done_.end();) {
    const bool ahead = std::any_of(in.stops.begin(), in.stops.end(), [&](const StopPoint& s) {
      return s.id == it->first && s.s - c.stop_offset >= in.s - c.at_stop_distance;
    });
    if (!ahead) {
      stop_sign_arrival_.erase(it->first);
      it = stop_sign_done_.erase(it);
    } else {
      ++it;
    }
  }

  for (const PedestrianInPath& p : in.pedestrians) {
    const double target = p.s - c.pedestrian_clearance;
    StopPoint stop{p.track_id, StopKind::kPedestrian, p.s};
    if (p.moving) {
      pedestrian_wait_.erase(p.track_id);
      pedestrian_passed_.erase(p.track_id);
    } else {
      if (pedestrian_passed_[p.track_id]) continue;
      if (in.speed < c.standstill_speed && target - in.s < c.pedestrian_wait_zone) {
        const auto [it, first] = pedestrian_wait_.try_emplace(p.track_id, in.now);
        if (in.now - it->second >= c.pedestrian_timeout) {
          pedestrian_passed_[p.track_id] = true;
          continue;
        }
      }
    }
    active.push_back({stop, std::max(target, std::min(in.s, p.s))});
  }

  const auto nearest =
      std::min_element(active.begin(), active.end(),
                       [](const Candidate& a, const Candidate& b) { return a.target < b.target; });
  out.stop = nearest->stop;
  out.stop_target_s = std::max(nearest->target, in.s);
  out.profile = plan_speed(c, in.s, in.speed, out.stop_target_s, true, in.limits);
  // A stop sign's remaining wait shows in the plan as a standing piece.
  if (nearest->stop.kind == StopKind::kStopSign) {
    const auto it = stop_sign_arrival_.find(nearest->stop.id);
    const double waited = it == stop_sign_arrival_.end() ? 0 : in.now - it->second;
    std::vector<SpeedPiece> pieces = out.profile.pieces();
    const Kinematics end = piece_end(pieces.back());
    pieces.push_back({end.s, std::max(0.0, end.v), 0, std::max(0.0, c.stop_sign_wait - waited)});
    out.profile = SpeedProfile(std::move(pieces));
  }
  return out;
}

}  // namespace zeus::reference
