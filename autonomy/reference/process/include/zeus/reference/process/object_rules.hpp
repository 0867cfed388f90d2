// What the objects around the car ask of the velocity plan, each cycle (no I/O; time is an
// input). People and animals are "vulnerable"; everything else is a thing.
//
// - Anything standing in the corridor (a cluster of this revolution or of the last second,
//   whose top is 0.3 m above the ground or more) stops the car 2.5 m before it: a person close
//   to the car is only partly in the beams, and a track may be lost for a few revolutions.
// - A confirmed thing track in the corridor stops the car 2 m before it.
// - Near a vulnerable cluster or track (within 8 m of the path) the car slows, from 15 m before
//   it: to 3 m/s for a person, 2 m/s for an animal (it may bolt across at 6 m/s, and at 2 m/s
//   the car covers less than the 3.5 m to where it would cross in the time it takes).
// - A vulnerable track in the corridor, or predicted into it within the horizon at its
//   constant velocity, is a pedestrian for the planner (a pseudo-obstacle 4 m before the point
//   it enters): while it moves it holds the car. When the plan cannot stop for it at
//   comfortable deceleration it is urgent: the car brakes at up to the envelope's limits.
// - A person standing at a crosswalk the path crosses (on it or within 3 m of its ends), who
//   has not just crossed the road, is waiting to cross: a standing pedestrian 4 m before the
//   crosswalk, passed after the planner's timeout (5 s). Only where the car can still stop for
//   it comfortably; one whom the car is already beside is passed slowly.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "zeus/reference/common/path.hpp"
#include "zeus/reference/planning/velocity_planner.hpp"
#include "zeus/reference/tracking/tracker.hpp"
#include "zeus/sim_world/map.hpp"

namespace zeus::reference::process {

// A cluster of the latest revolution as the path sees it.
struct SeenObject {
  double s = 0, lateral = 0;  // on the path
  double half_width = 0;      // across the line of sight
  double top = 0;             // its top return above the ground
  ObjectClass object_class = ObjectClass::kUnknown;
};

struct ObjectRulesConfig {
  double car_front_m = 3.7;            // the path's s is the rear axle's
  double corridor_half_m = 1.6;        // half the car's width and a margin, for people
  double thing_corridor_half_m = 1.3;  // for things (poles stand at the road edge)
  double caution_lateral_m = 8;
  double caution_before_m = 15;
  double person_caution_mps = 3.0;
  double animal_caution_mps = 2.0;
  double prediction_s = 3.0, prediction_step_s = 0.25;
  double moving_mps = 0.3;
  double crosswalk_margin_m = 3.0;    // beyond its ends, people are at it
  double comfort_decel = 1.2;         // the planner's
  double pedestrian_clearance = 4.0;  // the planner's
};

class ObjectRules {
 public:
  ObjectRules(ObjectRulesConfig config, const Path& path,
              const std::vector<sim_world::Crosswalk>& crosswalks);

  // Adds this cycle's stops, pedestrians and caution limits to `plan` (plan.s, plan.speed and
  // plan.now are the car's). `seen` is the latest revolution's, taken at `seen_t`.
  void apply(const std::vector<SeenObject>& seen, double seen_t,
             const std::vector<Track>& confirmed, VelocityPlanInput& plan);
  // Of the last apply: vulnerable objects near the path, and whether the pedestrians asked for
  // more than comfortable braking.
  int near_path() const { return near_path_; }
  bool urgent() const { return urgent_; }

 private:
  struct PathCrosswalk {
    double s_near = 0;  // where the path enters it
    sim_world::Crosswalk crosswalk;
  };
  ObjectRulesConfig config_;
  const Path& path_;
  std::vector<PathCrosswalk> crosswalks_;
  std::map<std::int64_t, std::pair<double, double>> blocked_until_;  // metre -> (until, s)
  std::set<std::uint64_t> on_road_;       // tracks seen on a crosswalk's roadway
  std::set<std::uint64_t> stopping_for_;  // people waiting to cross the car brakes for
  int near_path_ = 0;
  bool urgent_ = false;
};

}  // namespace zeus::reference::process
