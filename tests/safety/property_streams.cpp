#include "property_streams.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <sstream>

#include "rig.hpp"

namespace zeus::safety::test {
namespace {

class Stream {
 public:
  explicit Stream(std::uint64_t seed) : rng_(seed), config_(make_config(&encoder_)) {
    report_.speed_mps = uniform(0.0, 32.0);
    report_.steer_angle_rad = uniform(-0.3, 0.3);
    report_.gear = Gear::kDrive;
    steer_cmd_ = report_.steer_angle_rad;
  }

  // Runs the stream; returns an empty string or the first violated property.
  std::string run() {
    for (int k = 0; k < kStepsPerStream; ++k) {
      if (std::string v = one_step(k); !v.empty()) {
        std::ostringstream msg;
        msg << "step " << k << " (mode before " << to_string(state_.mode) << ") speed "
            << report_.speed_mps << ": " << v;
        return msg.str();
      }
    }
    return {};
  }

  std::uint64_t engaged_steps = 0;
  std::uint64_t safe_stop_steps = 0;

 private:
  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }
  bool chance(double p) { return std::bernoulli_distribution(p)(rng_); }
  double normal(double sigma) { return std::normal_distribution<>(0.0, sigma)(rng_); }

  std::optional<Command> make_command() {
    if (gap_ > 0) {
      --gap_;
      return std::nullopt;
    }
    if (chance(0.03)) gap_ = static_cast<int>(uniform(5, 25));  // the commander stalls
    steer_cmd_ += normal(0.15);
    accel_cmd_ += normal(0.4);
    Command c;
    c.stamp_ns = now_;
    c.steer_angle_rad = steer_cmd_;
    c.accel_mps2 = accel_cmd_;
    c.brake_decel_mps2 = chance(0.1) ? uniform(-1.0, 6.0) : 0.0;
    c.gear = chance(0.05) ? static_cast<Gear>(rng_() % kGearCount) : Gear::kNone;
    if (chance(0.05)) c.steer_angle_rad = uniform(-50.0, 50.0);  // spikes
    if (chance(0.05)) c.accel_mps2 = uniform(-20.0, 20.0);
    if (chance(0.02)) c.steer_angle_rad = std::numeric_limits<double>::quiet_NaN();
    if (chance(0.02)) c.accel_mps2 = std::numeric_limits<double>::infinity();
    if (chance(0.01)) c.brake_decel_mps2 = -std::numeric_limits<double>::infinity();
    if (chance(0.01)) c.gear = static_cast<Gear>(7);
    const bool valid = std::isfinite(c.steer_angle_rad) && std::isfinite(c.accel_mps2) &&
                       std::isfinite(c.brake_decel_mps2) && static_cast<int>(c.gear) < kGearCount;
    if (valid) last_valid_ns_ = now_;
    return c;
  }

  std::string one_step(int k) {
    const TimeNs dt = chance(0.05) ? static_cast<TimeNs>(uniform(1e6, 3e7)) : kPeriod;
    now_ += dt;
    const double dt_s = static_cast<double>(std::min(dt, kPeriod)) * 1e-9;

    // Driver and feedback.
    report_.driver_torque_nm = chance(0.01) ? 5.0 : 0.0;
    const bool overriding = report_.driver_torque_nm > config_.limits.override_steer_torque_nm;
    report_.stamp_ns = now_;
    report_.dbw_enabled = state_.last_sent.enable;  // the ECU follows our enable request
    std::array<RxEvent, 3> events{};
    for (std::uint32_t i = 0; i < events.size(); ++i) {
      events[i] = {i, now_, counter_, true};
    }
    counter_ = (counter_ + 1) % 16;
    if (chance(0.002)) events[0].checksum_ok = false;

    std::array<Request, 1> request{};
    std::size_t n_requests = 0;
    if (k == 0) request[n_requests++] = Request::kArm;
    if (k == 1) request[n_requests++] = Request::kEngage;
    if (k > 1 && chance(0.03)) {
      request[n_requests++] = kRequests[rng_() % kRequests.size()];
    }

    Inputs in;
    in.command = make_command();
    in.requests = {request.data(), n_requests};
    in.report = report_;
    in.rx_events = events;
    const StepResult r = step(config_, state_, in, now_);
    const Outputs& out = r.outputs;
    const Actuation& a = out.actuation;
    const Limits& l = config_.limits;
    const double v = std::fabs(report_.speed_mps);

    // Frames: on the whitelist and saying what the actuation says.
    for (const dbc::CanFrame& f : out.frames) {
      if (f.id != kSteerCmdId && f.id != kLongCmdId) return "frame off the whitelist";
    }
    const auto frames = decode(out);
    if (!frames) return "missing command frames";
    if (frames->steer_enable != a.enable || frames->long_enable != a.enable) {
      return "frame enable bit differs from the actuation";
    }
    if (std::fabs(frames->steer_angle_rad - a.steer_angle_rad) > 1e-6 ||
        std::fabs(frames->accel_mps2 - a.accel_mps2) > 1e-3) {
      return "frame values differ from the actuation";
    }
    if (!std::isfinite(a.steer_angle_rad) || !std::isfinite(a.accel_mps2) ||
        !std::isfinite(a.brake_decel_mps2)) {
      return "non-finite setpoint";
    }
    if (overriding && a.enable) return "actuating during a driver override";
    if (r.state.mode == Mode::kEngaged && now_ - last_valid_ns_ > l.command_timeout_ns) {
      return "ENGAGED on a command older than the timeout";
    }

    if (a.enable) {
      // Relative to the last sent setpoint, or to the car when actuation just started.
      const double prev_steer = prev_enabled_ ? prev_.steer_angle_rad : report_.steer_angle_rad;
      const double prev_accel = prev_enabled_ ? prev_.accel_mps2 : 0.0;
      const double prev_brake = prev_enabled_ ? prev_.brake_decel_mps2 : 0.0;
      const double eps = 1e-9;
      if (std::fabs(a.steer_angle_rad) > l.steer_angle_max_rad + eps) return "steer angle";
      if (std::fabs(a.steer_angle_rad - prev_steer) > max_steer_rate_radps(l, v) * dt_s + eps) {
        return "steer rate";
      }
      const double k_now = curvature_from_steer(l, a.steer_angle_rad);
      const double k_prev = curvature_from_steer(l, prev_steer);
      if (dt_s > 0 && v * v * std::fabs(k_now - k_prev) > l.lat_jerk_max_mps3 * dt_s + 1e-7) {
        return "lateral jerk";
      }
      if (v * v * std::fabs(k_now) > l.lat_accel_max_mps2 + 1e-7 &&
          std::fabs(a.steer_angle_rad) > std::fabs(prev_steer) + eps) {
        return "lateral acceleration rising beyond its bound";
      }
      if (a.accel_mps2 > l.accel_max_mps2 + eps || a.accel_mps2 < l.accel_min_mps2 - eps) {
        return "accel bounds";
      }
      if (r.state.mode == Mode::kSafeStop) {
        // Propulsion goes at once, then the deceleration ramps at the stop's jerk and the
        // brake never eases off (safe_stop_streams checks the whole profile).
        if (a.accel_mps2 > eps) return "propulsion in a safe stop";
        if (std::min(prev_accel, 0.0) - a.accel_mps2 > l.safe_stop_jerk_mps3 * dt_s + eps) {
          return "safe-stop jerk";
        }
        if (a.brake_decel_mps2 < prev_brake - eps) return "safe stop eased the brake";
      } else if (a.accel_mps2 - prev_accel > l.jerk_up_max_mps3 * dt_s + eps ||
                 prev_accel - a.accel_mps2 > l.jerk_down_max_mps3 * dt_s + eps) {
        return "longitudinal jerk";
      }
      if (v >= l.speed_max_mps && a.accel_mps2 > std::max(0.0, prev_accel) + eps) {
        return "accelerating at the speed cap";
      }
      if (a.brake_decel_mps2 < 0 || a.brake_decel_mps2 > l.brake_decel_max_mps2 + eps ||
          std::fabs(a.brake_decel_mps2 - prev_brake) > l.brake_rate_max_mps3 * dt_s + eps) {
        return "brake bounds or rate";
      }
      // The gear rule as sent: a request other than the reported gear (a shift pending) only
      // at standstill with the brake held and no propulsion, in every frame.
      if (a.gear != Gear::kNone && a.gear != report_.gear &&
          (v > l.standstill_speed_mps || a.brake_decel_mps2 < l.brake_hold_decel_mps2 ||
           a.accel_mps2 > 0.0)) {
        return "gear request pending while moving, without the brake held or with propulsion";
      }
    }
    engaged_steps += r.state.mode == Mode::kEngaged;
    safe_stop_steps += r.state.mode == Mode::kSafeStop;

    // The car: follows the setpoints with a lag while actuated, drifts otherwise.
    if (a.enable) {
      const double decel = a.accel_mps2 - a.brake_decel_mps2;
      report_.speed_mps = std::max(0.0, report_.speed_mps + decel * dt_s);
      report_.steer_angle_rad += 0.3 * (a.steer_angle_rad - report_.steer_angle_rad);
    } else {
      report_.speed_mps = std::max(0.0, report_.speed_mps + normal(0.05));
      report_.steer_angle_rad += normal(0.01);
    }
    prev_ = a;
    prev_enabled_ = a.enable;
    state_ = r.state;
    return {};
  }

  std::mt19937_64 rng_;
  TestEncoder encoder_;
  Config config_;
  State state_;
  VehicleReport report_;
  TimeNs now_ = kSecond;
  TimeNs last_valid_ns_ = -kSecond;
  std::uint32_t counter_ = 0;
  int gap_ = 0;
  double steer_cmd_ = 0.0;
  double accel_cmd_ = 0.0;
  Actuation prev_;
  bool prev_enabled_ = false;
};

}  // namespace

PropertySummary run_property_streams(long streams) {
  PropertySummary summary;
  for (long i = 0; i < streams && summary.failures < 5; ++i) {
    Stream stream(static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull + 1);
    const std::string violation = stream.run();
    ++summary.streams;
    if (!violation.empty()) {
      if (summary.failures == 0)
        summary.first_failure = "stream " + std::to_string(i) + ": " + violation;
      ++summary.failures;
    }
    summary.steps += kStepsPerStream;
    summary.engaged_steps += stream.engaged_steps;
    summary.safe_stop_steps += stream.safe_stop_steps;
  }
  return summary;
}

long count_from_env(const char* name, long fallback) {
  const char* env = std::getenv(name);
  if (env == nullptr) return fallback;
  const long n = std::strtol(env, nullptr, 10);
  return n > 0 ? n : fallback;
}

long property_streams_from_env(long fallback) {
  return count_from_env("ZEUS_SAFETY_PROPERTY_STREAMS", fallback);
}

}  // namespace zeus::safety::test
