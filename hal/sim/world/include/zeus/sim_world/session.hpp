// One run of a scenario without I/O: the world, the ego car (zeus-vehicle-sim's ECU and model,
// fed CAN frames), the scenario's timed faults, the GNSS solution model and the judge. Time is
// simulated nanoseconds since the run's start (t = 0 at the scenario's start pose); the caller
// decides whether that follows the wall clock or moves in lockstep. Sensor renderers read the
// world through snapshot(), which may be taken from other threads.
#pragma once

#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/hal/priority_mutex.hpp"
#include "zeus/sim_vehicle/simulator.hpp"
#include "zeus/sim_world/gnss_model.hpp"
#include "zeus/sim_world/judge.hpp"
#include "zeus/sim_world/rig.hpp"
#include "zeus/sim_world/scenario.hpp"
#include "zeus/sim_world/world.hpp"

namespace zeus::sim_world {

struct TimedPose {
  std::int64_t t_ns = 0;
  double x = 0, y = 0, yaw = 0;
  double speed_mps = 0, yaw_rate_radps = 0;
};

// The car's recent poses, interpolated (clamped to the ends): a LIDAR sweep's firings each get
// the pose at their own time.
class PoseHistory {
 public:
  void add(const TimedPose& pose);
  TimedPose at(std::int64_t t_ns) const;
  const TimedPose& latest() const { return poses_.back(); }
  bool empty() const { return poses_.empty(); }

 private:
  std::deque<TimedPose> poses_;  // increasing t, the last second
};

// What a sensor renders from: the scene at a time and the car's poses around it.
struct WorldSnapshot {
  double t_s = 0;
  Scene scene;
  PoseHistory poses;
};

struct SensorFaults {
  bool lidar_stopped = false, camera_stopped = false, gnss_stopped = false;
  bool gnss_outage = false;  // no sky by a scenario fault (tunnels come from the map)
  Vec2 gnss_offset_m;        // a scenario's jump
};

class Session {
 public:
  // The profile must outlive the session.
  Session(const Scenario& scenario, Map map, const vehicle::Profile& profile,
          sim_vehicle::SimOptions options);

  void on_frame(const dbc::CanFrame& frame);
  // Runs the car and the world up to t_ns in steps of at most 1 ms; report frames due go to out.
  void advance(std::int64_t t_ns, std::vector<dbc::CanFrame>& out);
  std::int64_t now_ns() const { return now_ns_; }

  // zeus-vehicle-sim's control requests, at the session's time.
  nlohmann::json handle(const nlohmann::json& request);
  nlohmann::json state_json() const;

  WorldSnapshot snapshot(std::int64_t t_ns) const;
  // The car's pose at t_ns from its recent history (clamped to it).
  TimedPose pose_at(std::int64_t t_ns) const;
  SensorFaults faults_at(std::int64_t t_ns) const;
  const Scenario& scenario() const { return scenario_; }
  const Map& map() const { return world_.map(); }
  // The car now; from the thread that advances the session (others use pose_at).
  TimedPose ego() const;
  const sim_vehicle::Simulator& vehicle() const { return vehicle_; }

  // The judge's verdict so far.
  JudgeResult judge_result() const;
  // Ground truth: the car, every actor and every light at the session's time.
  JudgeSample truth() const;

 private:
  void apply_faults(std::int64_t t_ns);
  JudgeSample sample_at(std::int64_t t_ns) const;

  Scenario scenario_;
  World world_;
  sim_vehicle::Simulator vehicle_;
  Judge judge_;
  std::vector<bool> fault_started_;
  std::int64_t now_ns_ = 0;
  std::int64_t next_judge_ns_ = 0;
  PoseHistory poses_;
  mutable hal::PriorityMutex mutex_;  // world triggers and poses, read by sensor threads
};

}  // namespace zeus::sim_world
