#include "zeus/sim_world/session.hpp"

#include <cmath>
#include <numbers>

namespace zeus::sim_world {
namespace {

constexpr std::int64_t kSubstepNs = 1'000'000;
constexpr std::int64_t kJudgePeriodNs = 10'000'000;
constexpr std::int64_t kHistoryNs = 1'000'000'000;

sim_vehicle::SimOptions with_start(sim_vehicle::SimOptions options, const StartPose& start) {
  options.initial_gear = *vehicle::parse_gear(start.gear);  // checked by the scenario reader
  options.initial_speed_mps = start.speed_mps;
  return options;
}

double wrap(double a) {
  return std::remainder(a, 2 * std::numbers::pi);
}

JudgedKind judged_kind(ActorKind kind) {
  switch (kind) {
    case ActorKind::kPedestrian:
      return JudgedKind::kPedestrian;
    case ActorKind::kDeer:
      return JudgedKind::kAnimal;
    case ActorKind::kCar:
    case ActorKind::kParkedCar:
      return JudgedKind::kVehicle;
    case ActorKind::kBox:
      return JudgedKind::kObstacle;
  }
  return JudgedKind::kObstacle;
}

}  // namespace

void PoseHistory::add(const TimedPose& pose) {
  if (!poses_.empty() && pose.t_ns <= poses_.back().t_ns) poses_.pop_back();
  poses_.push_back(pose);
  while (poses_.size() > 2 && poses_.back().t_ns - poses_.front().t_ns > kHistoryNs)
    poses_.pop_front();
}

TimedPose PoseHistory::at(std::int64_t t_ns) const {
  if (poses_.empty()) return {t_ns};
  if (t_ns <= poses_.front().t_ns) return poses_.front();
  if (t_ns >= poses_.back().t_ns) return poses_.back();
  // Poses are 1 ms apart: a binary search finds the pair around t.
  auto hi = std::lower_bound(poses_.begin(), poses_.end(), t_ns,
                             [](const TimedPose& p, std::int64_t t) { return p.t_ns < t; });
  auto lo = hi - 1;
  const double f = static_cast<double>(t_ns - lo->t_ns) / static_cast<double>(hi->t_ns - lo->t_ns);
  TimedPose p = *lo;
  p.t_ns = t_ns;
  p.x += (hi->x - lo->x) * f;
  p.y += (hi->y - lo->y) * f;
  p.yaw = wrap(lo->yaw + wrap(hi->yaw - lo->yaw) * f);
  p.speed_mps += (hi->speed_mps - lo->speed_mps) * f;
  return p;
}

Session::Session(const Scenario& scenario, Map map, const vehicle::Profile& profile,
                 sim_vehicle::SimOptions options)
    : scenario_(scenario),
      world_(build_world(scenario, map)),
      vehicle_(profile, with_start(options, scenario.start), 0),
      judge_(std::move(map), scenario),
      fault_started_(scenario.faults.size(), false) {
  const auto placed = vehicle_.handle({{"cmd", "set_state"},
                                       {"x_m", scenario.start.x},
                                       {"y_m", scenario.start.y},
                                       {"yaw_rad", scenario.start.yaw_rad}},
                                      0);
  if (!placed.value("ok", false)) throw std::logic_error("set_state refused: " + placed.dump());
  poses_.add(ego());
  world_.update(0, Pose::planar(scenario.start.x, scenario.start.y, scenario.start.yaw_rad));
  judge_.observe(sample_at(0));
  next_judge_ns_ = kJudgePeriodNs;
}

TimedPose Session::ego() const {
  const auto& s = vehicle_.vehicle();
  return {now_ns_, s.x_m, s.y_m, s.yaw_rad, s.speed_mps, s.yaw_rate_radps};
}

void Session::on_frame(const dbc::CanFrame& frame) {
  vehicle_.on_frame(frame, now_ns_);
}

void Session::apply_faults(std::int64_t t_ns) {
  const double t = static_cast<double>(t_ns) * 1e-9;
  for (std::size_t i = 0; i < scenario_.faults.size(); ++i) {
    const FaultSpec& f = scenario_.faults[i];
    if (fault_started_[i] || t < f.t_s) continue;
    fault_started_[i] = true;
    if (f.kind == FaultKind::kDriverOverride) {
      vehicle_.handle({{"cmd", "override"},
                       {"steer_torque_nm", f.steer_torque_nm},
                       {"accel_pedal_pct", f.accel_pedal_pct},
                       {"brake_pedal_pct", f.brake_pedal_pct},
                       {"duration_s", f.duration_s}},
                      t_ns);
    } else if (f.kind == FaultKind::kCanFeedbackStop) {
      vehicle_.handle({{"cmd", "silence"}, {"duration_s", f.duration_s}}, t_ns);
    }
  }
}

void Session::advance(std::int64_t t_ns, std::vector<dbc::CanFrame>& out) {
  while (now_ns_ < t_ns) {
    const std::int64_t next = std::min(t_ns, (now_ns_ / kSubstepNs + 1) * kSubstepNs);
    apply_faults(now_ns_);
    vehicle_.advance(next, out);
    std::lock_guard lock(mutex_);
    now_ns_ = next;
    const TimedPose pose = ego();
    poses_.add(pose);
    world_.update(static_cast<double>(now_ns_) * 1e-9, Pose::planar(pose.x, pose.y, pose.yaw));
    if (now_ns_ >= next_judge_ns_) {
      judge_.observe(sample_at(now_ns_));
      next_judge_ns_ += kJudgePeriodNs;
    }
  }
}

nlohmann::json Session::handle(const nlohmann::json& request) {
  std::lock_guard lock(mutex_);
  return vehicle_.handle(request, now_ns_);
}

nlohmann::json Session::state_json() const {
  std::lock_guard lock(mutex_);
  auto state = vehicle_.state_json();
  state["t_s"] = static_cast<double>(now_ns_) * 1e-9;
  return state;
}

WorldSnapshot Session::snapshot(std::int64_t t_ns) const {
  std::lock_guard lock(mutex_);
  const double t = static_cast<double>(t_ns) * 1e-9;
  return {t, world_.scene(t), poses_};
}

TimedPose Session::pose_at(std::int64_t t_ns) const {
  std::lock_guard lock(mutex_);
  return poses_.at(t_ns);
}

SensorFaults Session::faults_at(std::int64_t t_ns) const {
  const double t = static_cast<double>(t_ns) * 1e-9;
  SensorFaults out;
  for (const FaultSpec& f : scenario_.faults) {
    if (!f.active(t)) continue;
    switch (f.kind) {
      case FaultKind::kSensorStop:
        (f.sensor == "lidar"    ? out.lidar_stopped
         : f.sensor == "camera" ? out.camera_stopped
                                : out.gnss_stopped) = true;
        break;
      case FaultKind::kGnssOutage:
        out.gnss_outage = true;
        break;
      case FaultKind::kGnssJump:
        out.gnss_offset_m = out.gnss_offset_m + f.offset_m;
        break;
      default:
        break;
    }
  }
  return out;
}

JudgeSample Session::sample_at(std::int64_t t_ns) const {
  const double t = static_cast<double>(t_ns) * 1e-9;
  const TimedPose pose = ego();
  JudgeSample s;
  s.t_s = t;
  s.position = {pose.x, pose.y};
  s.yaw = pose.yaw;
  s.speed_mps = pose.speed_mps;
  s.yaw_rate_radps = pose.yaw_rate_radps;
  const auto& actors = world_.actors();
  for (std::size_t i = 0; i < actors.size(); ++i) {
    const ActorState state = world_.actor_state(i, t);
    JudgedActor a;
    a.name = actors[i].name;
    a.kind =
        i < scenario_.actors.size() ? judged_kind(scenario_.actors[i].kind) : JudgedKind::kObstacle;
    a.position = state.position;
    a.yaw = state.yaw;
    a.velocity = state.velocity;
    a.round = actors[i].shape == ActorShape::kCylinder;
    a.half_size = a.round ? Vec2{actors[i].size.x / 2, actors[i].size.x / 2}
                          : Vec2{actors[i].size.x / 2, actors[i].size.y / 2};
    s.actors.push_back(std::move(a));
  }
  for (const TrafficLightSpec& light : world_.map().lights)
    s.lights.push_back(light_colour(light, t));
  return s;
}

JudgeResult Session::judge_result() const {
  std::lock_guard lock(mutex_);
  return judge_.result();
}

JudgeSample Session::truth() const {
  std::lock_guard lock(mutex_);
  return sample_at(now_ns_);
}

}  // namespace zeus::sim_world
