#include "safe_stop_streams.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <random>
#include <sstream>

#include "property_streams.hpp"
#include "rig.hpp"

namespace zeus::safety::test {
namespace {

constexpr int kMovingHorizon = 100;   // steps: the ramp to |safe_stop_decel| takes <= 0.96 s
constexpr int kStandstillSteps = 30;  // steps checked once stopped (brake hold)
constexpr double kEps = 1e-9;
constexpr double kDt = 0.01;

// The profile encoder's split, written out independently of the core.
double propulsion(const Limits& l, const Actuation& a) {
  return std::max(a.accel_mps2, l.propulsion_min_mps2);
}
double brake(const Limits& l, const Actuation& a) {
  return std::max(a.brake_decel_mps2, std::max(0.0, l.propulsion_min_mps2 - a.accel_mps2));
}
double decel(const Limits& l, const Actuation& a) {
  return brake(l, a) - propulsion(l, a);
}

class Stop {
 public:
  explicit Stop(std::uint64_t seed) : rng_(seed), config_(make_config(&encoder_)) {
    Limits& l = config_.limits;
    // Powertrains from "brakes only" to "regenerates a lot".
    static constexpr std::array kFloors{0.0, -0.5, -1.0, -2.0, -10.0};
    l.propulsion_min_mps2 = kFloors[rng_() % kFloors.size()];
    encoder_.propulsion_min_mps2 = l.propulsion_min_mps2;
    slow_ = chance(0.5);
    speed_ = slow_ ? uniform(0.0, 2.5) : uniform(2.5, 29.9);
    report_.speed_mps = speed_;
    report_.gear = Gear::kDrive;
    report_.has_wheel_speeds = chance(0.5);
    const double v2 = speed_ * speed_;
    const double lateral = v2 > 0 ? steer_from_curvature(l, l.lat_accel_max_mps2 / v2) : 1e9;
    const double envelope = std::min(l.steer_angle_max_rad, lateral);
    report_.steer_angle_rad = uniform(-envelope, envelope);
    pre_.enable = true;
    pre_.steer_angle_rad = report_.steer_angle_rad;
    pre_.accel_mps2 = uniform(l.accel_min_mps2, l.accel_max_mps2);
    pre_.brake_decel_mps2 = chance(0.4) ? 0.0 : uniform(0.0, l.brake_decel_max_mps2);
    trigger_ = static_cast<int>(rng_() % 3);
  }

  std::string run() {
    if (!step_once(std::nullopt, {})) return "no feedback step";
    const std::array arm{Request::kArm};
    if (!step_once(std::nullopt, arm) || state_.mode != Mode::kArmed) return "not armed";
    // The engage command is 95 ms old for the timeout trigger: the next step times it out.
    Command c;
    c.stamp_ns = now_ + kPeriod - (trigger_ == 2 ? 95 * kMillisecond : 0);
    c.steer_angle_rad = pre_.steer_angle_rad;
    const std::array engage{Request::kEngage};
    if (!step_once(c, engage) || state_.mode != Mode::kEngaged) return "not engaged";
    state_.last_sent = pre_;  // the actuation the stop starts from

    const double stop = -config_.limits.safe_stop_decel_mps2;
    const double jerk = config_.limits.safe_stop_jerk_mps3;
    const double before = decel(config_.limits, pre_);
    Actuation prev = pre_;
    int still = 0;
    for (int k = 0; k < kMovingHorizon + kStandstillSteps && still < kStandstillSteps; ++k) {
      std::optional<Command> command;
      std::array<Request, 1> request{trigger_ == 0 ? Request::kEstop : Request::kDisengage};
      std::size_t n_requests = k == 0 && trigger_ != 2 ? 1 : 0;
      if (trigger_ != 2) {  // the client keeps commanding (full throttle): the stop ignores it
        Command keep;
        keep.stamp_ns = now_ + kPeriod;
        keep.accel_mps2 = config_.limits.accel_max_mps2;
        command = keep;
      }
      if (!step_once(command, {request.data(), n_requests})) return fail(k, "no step");
      if (state_.mode != Mode::kSafeStop) return fail(k, "not in SAFE_STOP");
      const Actuation& a = out_.actuation;
      if (const std::string v = check(k, a, prev, before, stop, jerk); !v.empty()) {
        return fail(k, v);
      }
      // The car: a point mass braked by what the frames command.
      const double d = decel(config_.limits, a);
      const double next = std::max(0.0, speed_ - d * kDt);
      if (next > speed_) return fail(k, "the car sped up");
      speed_ = next;
      report_.speed_mps = speed_;
      if (speed_ <= config_.limits.standstill_speed_mps) ++still;
      if (k >= kMovingHorizon && still == 0) break;
      // A fast stop is checked until its ramp is done (it then only holds that deceleration);
      // a slow one on to standstill and the brake hold.
      if (!slow_ && k >= 10 && d >= std::max(stop, before) - kEps) break;
      prev = a;
    }
    if (still > 0) {
      ++standstills;
      const Actuation& a = out_.actuation;
      if (a.brake_decel_mps2 < config_.limits.brake_hold_decel_mps2 || !a.brake_hold) {
        return fail(-1, "brake not held at standstill");
      }
    }
    return {};
  }

  std::uint64_t steps = 0;
  long standstills = 0;

 private:
  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }
  bool chance(double p) { return std::bernoulli_distribution(p)(rng_); }

  std::string check(int k, const Actuation& a, const Actuation& prev, double before, double stop,
                    double jerk) const {
    const Limits& l = config_.limits;
    if (!a.enable) return "not actuating";
    if (propulsion(l, a) > kEps) return "propulsion during the stop";
    if (a.accel_mps2 < l.accel_min_mps2 - kEps) return "accel below accel_min";
    if (a.brake_decel_mps2 < prev.brake_decel_mps2 - kEps) return "brake demand decreased";
    if (brake(l, a) < brake(l, prev) - kEps) return "friction brake decreased";
    const double d = decel(l, a);
    if (d < before - kEps) return "decelerates less than before the stop";
    if (d < decel(l, prev) - kEps) return "deceleration lowered";
    const double ramp = std::min(stop, std::max(before, 0.0) + (k + 1) * jerk * kDt);
    if (d < ramp - kEps) return "slower than the ramp toward the stop's deceleration";
    const bool moving = speed_ > l.standstill_speed_mps;
    if (k > 0 && moving && d - decel(l, prev) > jerk * kDt + kEps) return "deceleration jerk";
    const double rate = max_steer_rate_radps(l, speed_) * kDt;
    if (std::fabs(a.steer_angle_rad - prev.steer_angle_rad) > rate + kEps) return "steer rate";
    return {};
  }

  std::string fail(int k, const std::string& what) const {
    std::ostringstream msg;
    msg << "pre-stop accel " << pre_.accel_mps2 << " brake " << pre_.brake_decel_mps2 << " steer "
        << pre_.steer_angle_rad << " propulsion_min " << config_.limits.propulsion_min_mps2
        << " trigger " << trigger_ << ": step " << k << " speed " << speed_ << " accel "
        << out_.actuation.accel_mps2 << " brake " << out_.actuation.brake_decel_mps2 << ": "
        << what;
    return msg.str();
  }

  bool step_once(std::optional<Command> command, std::span<const Request> requests) {
    now_ += kPeriod;
    std::array<RxEvent, 3> events{};
    for (std::uint32_t i = 0; i < events.size(); ++i) events[i] = {i, now_, counter_, true};
    counter_ = (counter_ + 1) % 16;
    report_.stamp_ns = now_;
    report_.dbw_enabled = state_.last_sent.enable;  // the ECU follows
    report_.wheel_speed_mps.fill(report_.has_wheel_speeds ? speed_ : 0.0);
    Inputs in;
    in.command = command;
    in.requests = requests;
    in.report = report_;
    in.rx_events = events;
    const StepResult r = step(config_, state_, in, now_);
    state_ = r.state;
    out_ = r.outputs;
    ++steps;
    return !out_.faults.any();
  }

  std::mt19937_64 rng_;
  TestEncoder encoder_;
  Config config_;
  State state_;
  Outputs out_;
  VehicleReport report_;
  Actuation pre_;
  double speed_ = 0.0;
  bool slow_ = false;  // starts slow enough to stop within the horizon
  int trigger_ = 0;    // 0 estop, 1 disengage, 2 command timeout
  TimeNs now_ = kSecond;
  std::uint32_t counter_ = 0;
};

}  // namespace

SafeStopSummary run_safe_stop_streams(long stops) {
  SafeStopSummary summary;
  for (long i = 0; i < stops && summary.failures < 5; ++i) {
    Stop stop(static_cast<std::uint64_t>(i) * 0xD1B54A32D192ED03ull + 7);
    const std::string violation = stop.run();
    ++summary.stops;
    if (!violation.empty()) {
      if (summary.failures == 0)
        summary.first_failure = "stop " + std::to_string(i) + ": " + violation;
      ++summary.failures;
    }
    summary.steps += stop.steps;
    summary.standstills += stop.standstills;
  }
  return summary;
}

long safe_stop_streams_from_env(long fallback) {
  return count_from_env("ZEUS_SAFETY_SAFE_STOP_STREAMS", fallback);
}

}  // namespace zeus::safety::test
