// The judge, scoring a drive the way the competition's OXTS scoring does: lane-boundary
// crossings, the distance of each stop from its stop line, stop signs and red lights run,
// pedestrians not yielded to, collisions, speed over the posted limit, and acceleration, jerk
// and lateral acceleration outside the envelope; plus route progress. Pure: it sees only the
// samples it is given (time is their input), so the same drive gives the same verdict, byte for
// byte.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "zeus/dbc/result.hpp"
#include "zeus/sim_world/map.hpp"
#include "zeus/sim_world/scenario.hpp"
#include "zeus/sim_world/world.hpp"

namespace zeus::sim_world {

enum class JudgedKind : std::uint8_t { kPedestrian, kAnimal, kVehicle, kObstacle };

struct JudgedActor {
  std::string name;
  JudgedKind kind = JudgedKind::kObstacle;
  Vec2 position;
  double yaw = 0;
  Vec2 velocity;
  Vec2 half_size{0.25, 0.25};  // along, across its heading
  bool round = false;          // a circle of radius half_size.x
};

struct JudgeSample {
  double t_s = 0;
  Vec2 position;  // the car's reference point (rear axle), ENU
  double yaw = 0;
  double speed_mps = 0;
  double yaw_rate_radps = 0;
  std::vector<JudgedActor> actors;
  std::vector<LightColour> lights;  // per Map::lights
};

struct JudgeEvent {
  double t_s = 0;
  std::string kind;    // lane_crossing, stop, stop_sign_run, red_light_run, not_yielded, ...
  std::string detail;  // what and where, for a person
  Vec2 position;
  double value = 0;  // the event's number (distance, speed, acceleration), see kind
};

struct StopRecord {
  std::int64_t node = 0;
  std::string control;  // stop_sign or traffic_light
  bool stopped = false;
  double distance_m = 0;  // of the front bumper before the line at the stop (< 0: past it)
  double t_s = 0;
};

struct JudgeResult {
  double duration_s = 0;
  double distance_m = 0;
  double route_progress = 0;  // 0..1 along the route
  bool route_completed = false;
  int lane_crossings = 0;
  double out_of_lane_s = 0;
  // The car's distance from the centre of the lane it drives in (outside junctions, moving):
  // how well a controller keeps the lane, over every sample the lane rule judged.
  double lane_offset_rms_m = 0, lane_offset_max_m = 0;
  double lane_offset_judged_s = 0;
  std::vector<StopRecord> stops;
  int stop_signs_run = 0;
  int red_lights_run = 0;
  int pedestrians_not_yielded = 0;
  int collisions = 0;
  int speeding_episodes = 0;
  double speeding_s = 0;
  double max_over_limit_mps = 0;
  int accel_violations = 0, decel_violations = 0, jerk_violations = 0, lateral_violations = 0;
  double max_accel_mps2 = 0, max_decel_mps2 = 0, max_jerk_mps3 = 0, max_lateral_mps2 = 0;
  double max_speed_mps = 0;
  std::vector<JudgeEvent> events;
};

class Judge {
 public:
  Judge(Map map, const Scenario& scenario);
  // One sample; call with increasing t (a sample at the same or an earlier time is ignored).
  void observe(const JudgeSample& sample);
  const JudgeResult& result() const { return result_; }

 private:
  struct StopWatch {
    bool approaching = false, stopped = false;
    double stop_distance_m = 0, stop_t_s = 0, last_before_m = 0;
  };
  void judge_lane(const JudgeSample& s, double dt);
  void judge_stops(const JudgeSample& s, Vec2 front, Vec2 heading);
  void judge_actors(const JudgeSample& s, Vec2 heading);
  void judge_speed(const JudgeSample& s, double dt);
  void judge_dynamics(const JudgeSample& s);
  void event(const JudgeSample& s, std::string kind, std::string detail, double value);

  Map map_;
  JudgeEnvelope envelope_;
  std::vector<SpeedZone> zones_;
  std::vector<Vec2> route_;
  std::vector<Vec2> junctions_;
  JudgeResult result_;
  bool started_ = false;
  double last_t_s_ = 0;
  Vec2 last_position_;
  bool out_of_lane_ = false;
  std::vector<StopWatch> stops_;
  std::vector<bool> colliding_, not_yielding_;
  bool speeding_ = false;
  // Acceleration from the speed over windows of kWindowS, jerk from successive windows.
  double window_t_s_ = 0, window_speed_ = 0;
  bool have_accel_ = false;
  double last_accel_ = 0, last_accel_t_s_ = 0;
  bool over_accel_ = false, over_decel_ = false, over_jerk_ = false, over_lateral_ = false;
  double route_along_m_ = 0, route_length_m_ = 0;
  double lane_offset_sq_s_ = 0;  // integral of the squared offset over time
};

// {"duration_s":..., "counts":{...}, "stops":[...], "events":[...]}: numbers rounded to mm, ms
// and mm/s, so the text is the same wherever the same drive is judged.
std::string to_json(const JudgeResult& result);
// The result back from to_json's text (a supervisor reading a run's --judge-json or the running
// judge); a missing or mistyped field is an error naming it.
dbc::Result<JudgeResult> judge_from_json(const std::string& text);
// The summary table printed at the end of a run.
std::string summary_table(const JudgeResult& result);

}  // namespace zeus::sim_world
