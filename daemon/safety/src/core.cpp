// step(): one control period. Order matters and is fixed:
//   1 time  2 feedback checks  3 command  4 health  5 automatic events  6 operator requests
//   7 actuation for the mode  8 frames through the whitelist.
// Automatic events come before requests so a request never overrules what the car just said
// (an override in the same step as `engage` wins).
#include "zeus/safety/core.hpp"

#include <algorithm>
#include <cmath>

#include "envelope.hpp"
#include "rx_checks.hpp"
#include "steer_torque.hpp"

namespace zeus::safety {
namespace {

using detail::ClampLog;

// The frames an encoder emits, each checked against the whitelist, its message's minimum
// interval and read back by the profile's decoder before it is kept. `tracks` are the step's
// working copy of State::tx.
class CheckedSink final : public FrameSink {
 public:
  CheckedSink(const Config& config, const Actuation& actuation, Outputs& outputs,
              Counters& counters, std::array<TxTrack, kMaxTxMessages>& tracks, double& brake_on_bus,
              TimeNs now_ns)
      : config_(config),
        actuation_(actuation),
        outputs_(outputs),
        counters_(counters),
        tracks_(tracks),
        brake_on_bus_(brake_on_bus),
        now_ns_(now_ns) {}

  void send(const dbc::CanFrame& frame) override {
    const std::optional<std::size_t> entry = whitelist_entry(frame);
    if (!entry) {
      outputs_.faults.set(Fault::kTxNotWhitelisted);
      ++counters_.tx_dropped;
    } else if (too_soon(*entry)) {
      outputs_.faults.set(Fault::kTxRate);
      ++counters_.tx_dropped;
    } else if (const auto decoded = read_back(frame);
               !decoded || !matches(*decoded, actuation_, config_.limits)) {
      outputs_.faults.set(Fault::kTxMismatch);
      ++counters_.tx_dropped;
    } else if (!outputs_.frames.push_back(frame)) {
      outputs_.faults.set(Fault::kTxOverflow);
      ++counters_.tx_dropped;
    } else {
      ++counters_.tx_frames;
      if (*entry < tracks_.size()) tracks_[*entry] = TxTrack{true, now_ns_};
      remember_brake(*decoded);
    }
  }

 private:
  std::optional<std::size_t> whitelist_entry(const dbc::CanFrame& frame) const {
    if (frame.error || frame.remote) return std::nullopt;
    const auto& list = config_.tx_whitelist;
    const auto it = std::find_if(list.begin(), list.end(), [&](const TxMessage& m) {
      return m.id == frame.id && m.extended == frame.extended && m.len == frame.len;
    });
    if (it == list.end()) return std::nullopt;
    return static_cast<std::size_t>(it - list.begin());
  }

  // Sooner after this message's previous frame than its minimum interval (also a second frame
  // of one id within one step).
  bool too_soon(std::size_t entry) const {
    const TimeNs min_interval = config_.tx_whitelist[entry].min_interval_ns;
    if (min_interval <= 0 || entry >= tracks_.size()) return false;
    const TxTrack& track = tracks_[entry];
    return track.sent && now_ns_ - track.last_ns < min_interval;
  }

  // The frame's bytes, decoded by the profile (checked against the step's actuation); without
  // a decoder nothing can be checked, so nothing leaves.
  std::optional<DecodedCommand> read_back(const dbc::CanFrame& frame) const {
    if (config_.decoder == nullptr) return std::nullopt;
    return config_.decoder->decode(frame);
  }

  void remember_brake(const DecodedCommand& decoded) {
    for (const TxValue& v : decoded.values) {
      if (v.quantity == TxQuantity::kBrakeDecel) brake_on_bus_ = v.value;
    }
  }

  const Config& config_;
  const Actuation& actuation_;
  Outputs& outputs_;
  Counters& counters_;
  std::array<TxTrack, kMaxTxMessages>& tracks_;
  double& brake_on_bus_;
  TimeNs now_ns_;
};

// Everything one step works on, so the helpers below stay small.
struct Step {
  const Config& config;
  const Limits& limits;
  State& state;
  Outputs& out;
  TimeNs now_ns;
  double dt_s = 0.0;
  double speed_mps = 0.0;  // the plausible speed (Outputs::plausible_speed_mps)
  std::array<TxTrack, kMaxTxMessages> tx_before{};  // State::tx of the previous step
  double brake_on_bus_before = 0.0;                 // State::brake_on_bus_mps2 likewise
};

bool valid_gear(Gear gear) {
  return static_cast<int>(gear) < kGearCount;
}

std::optional<CommandRejection> check_command(const Command& c, const State& state, TimeNs now_ns) {
  const auto reject = [&](CommandField field, double value) {
    return CommandRejection{field, value, c.sequence};
  };
  const bool out_of_order = state.last_command && c.stamp_ns < state.last_command->stamp_ns;
  if (c.stamp_ns > now_ns || out_of_order) {
    return reject(CommandField::kStamp, static_cast<double>(c.stamp_ns));
  }
  if (!std::isfinite(c.steer_angle_rad))
    return reject(CommandField::kSteerAngle, c.steer_angle_rad);
  if (!std::isfinite(c.accel_mps2)) return reject(CommandField::kAccel, c.accel_mps2);
  if (!std::isfinite(c.brake_decel_mps2)) return reject(CommandField::kBrake, c.brake_decel_mps2);
  if (!valid_gear(c.gear)) return reject(CommandField::kGear, static_cast<double>(c.gear));
  return std::nullopt;
}

void take_command(Step& s, const Command& command) {
  s.out.rejected = check_command(command, s.state, s.now_ns);
  if (s.out.rejected) {
    ++s.state.counters.commands_rejected;
    return;
  }
  s.state.last_command = command;
  ++s.state.counters.commands_accepted;
}

// Commands are per lease: one commander never drives (or engages) on another's command.
bool command_fresh(const Step& s, const Inputs& inputs) {
  return s.out.command_age_ns <= s.limits.command_timeout_ns &&
         s.state.last_command->lease == inputs.lease;
}

// A condition that faults once it has held for longer than `grace` (restarts when it clears).
void fault_if_persistent(Step& s, std::optional<TimeNs>& since, bool condition, TimeNs grace,
                         Fault fault) {
  if (!condition) {
    since.reset();
    return;
  }
  if (!since) since = s.now_ns;
  if (s.now_ns - *since > grace) s.out.faults.set(fault);
}

// Keeps `v` the largest finite |speed| seen.
void consider_speed(double& v, double speed_mps) {
  if (std::isfinite(speed_mps)) v = std::max(v, std::fabs(speed_mps));
}

// The highest speed the car can plausibly have: a source reading low (forged, stuck, late)
// never lowers it faster than a car can brake.
double plausible_speed(const Step& s, const Inputs& inputs) {
  double v = 0.0;
  if (s.state.report) {
    consider_speed(v, s.state.report->speed_mps);
    if (s.state.report->has_wheel_speeds) {
      for (const double w : s.state.report->wheel_speed_mps) consider_speed(v, w);
    }
  }
  if (inputs.reference_speed_mps) consider_speed(v, *inputs.reference_speed_mps);
  return std::max(v, s.state.plausible_speed_mps - s.limits.plausible_decel_mps2 * s.dt_s);
}

// Vehicle speed against the mean wheel speed, where the profile reports both.
bool speeds_disagree(const Limits& l, const std::optional<VehicleReport>& report) {
  if (!report || !report->has_wheel_speeds) return false;
  double mean = 0.0;
  for (const double w : report->wheel_speed_mps) mean += std::fabs(w) / 4.0;
  const double v = std::fabs(report->speed_mps);
  const double tolerance =
      std::max(l.speed_mismatch_mps, l.speed_mismatch_fraction * std::max(v, mean));
  return !(std::fabs(v - mean) <= tolerance);  // NaN disagrees
}

// The bus and the ECU: another sender of our ids, a sick controller, an ECU whose enable
// state is not the one we request, speed sources that disagree.
void check_bus_and_ecu(Step& s, const Inputs& inputs) {
  State& state = s.state;
  s.out.foreign_frames = inputs.foreign_frames;
  if (inputs.foreign_frames > 0) {
    s.out.faults.set(Fault::kForeignSender);
    state.counters.foreign_frames += inputs.foreign_frames;
    if (!state.foreign_id) state.foreign_id = inputs.foreign_id;
  }
  s.out.bus_health = inputs.bus_health;
  if (inputs.bus_health >= BusHealth::kPassive) s.out.faults.set(Fault::kBusError);
  const bool enable_differs = state.report && state.report->dbw_enabled != state.last_sent.enable;
  fault_if_persistent(s, state.ecu_enable_mismatch_since_ns, enable_differs,
                      s.limits.ecu_enable_grace_ns, Fault::kEcuEnableMismatch);
  fault_if_persistent(s, state.speed_mismatch_since_ns, speeds_disagree(s.limits, state.report),
                      s.limits.speed_mismatch_debounce_ns, Fault::kSpeedMismatch);
}

void update_health(Step& s, std::span<const zeus::hal::DriverHealth> reports) {
  const auto& rules = s.limits.health_rules;
  for (std::size_t i = 0; i < rules.size(); ++i) {
    for (const auto& report : reports) {
      if (report.name == rules[i].sensor) s.state.health[i] = report.status;
    }
    HealthReaction reaction = HealthReaction::kIgnore;
    switch (s.state.health[i]) {
      case zeus::hal::HealthStatus::kOk:
        break;
      case zeus::hal::HealthStatus::kDegraded:
        reaction = std::min(rules[i].reaction, HealthReaction::kWarn);
        break;
      case zeus::hal::HealthStatus::kStale:
      case zeus::hal::HealthStatus::kDead:
        reaction = rules[i].reaction;
        break;
    }
    if (reaction > s.out.health_reaction) {
      s.out.health_reaction = reaction;
      s.out.health_rule = static_cast<int>(i);
    }
  }
}

bool override_active(const Limits& l, const std::optional<VehicleReport>& report) {
  if (!report) return false;
  const VehicleReport& r = *report;
  return std::fabs(r.driver_torque_nm) > l.override_steer_torque_nm ||
         r.brake_pedal > l.override_brake_pedal || r.accel_pedal > l.override_accel_pedal ||
         r.override_steer || r.override_accel || r.override_brake;
}

double speed_cap(const Step& s) {
  if (s.out.health_reaction >= HealthReaction::kSlow) {
    return std::min(s.limits.speed_max_mps, s.limits.slow_speed_mps);
  }
  return s.limits.speed_max_mps;
}

// Nothing actuated; setpoints mirror the car so the disabled frames are plausible.
Actuation disabled(const State& state) {
  Actuation a;
  if (state.report) a.steer_angle_rad = state.report->steer_angle_rad;
  return a;
}

// Moves to the table's target for `event`; false when the table has no such edge.
bool apply(Step& s, Event event) {
  const std::optional<Mode> to = next_mode(s.state.mode, event);
  if (!to) return false;
  const Mode from = s.state.mode;
  if (*to == from) return true;
  s.state.mode = *to;
  s.out.transition = Transition{from, event, *to};
  switch (*to) {
    case Mode::kEngaged:
      // Start from where the car is: no step in steering, no longitudinal demand.
      s.state.last_sent = disabled(s.state);
      s.state.last_sent.enable = true;
      break;
    case Mode::kSafeStop:
      ++s.state.counters.safe_stops;
      break;
    case Mode::kFault:
      ++s.state.counters.faults;
      break;
    case Mode::kStandby:
    case Mode::kArmed:
      break;
  }
  if (event == Event::kOverride) ++s.state.counters.overrides;
  if (event == Event::kCommandTimeout) ++s.state.counters.command_timeouts;
  return true;
}

// Why a legal edge is refused right now (Refusal::kNone = go ahead).
Refusal guard(const Step& s, Request request) {
  const std::optional<VehicleReport>& report = s.state.report;
  switch (request) {
    case Request::kArm:
      if (!s.out.feedback_complete) return Refusal::kNoFeedback;
      if (s.out.override_active) return Refusal::kOverrideActive;
      if (s.out.health_reaction == HealthReaction::kSafeStop) return Refusal::kHealth;
      return Refusal::kNone;
    case Request::kEngage:
      if (!s.out.command_fresh) return Refusal::kNoFreshCommand;
      if (s.out.health_reaction == HealthReaction::kSafeStop) return Refusal::kHealth;
      if (s.speed_mps > speed_cap(s)) return Refusal::kOverspeed;
      if (std::fabs(report->steer_angle_rad) > detail::steer_envelope_rad(s.limits, s.speed_mps)) {
        return Refusal::kSteerOutsideEnvelope;
      }
      return Refusal::kNone;
    case Request::kReset:
      if (report && report->dbw_fault) return Refusal::kEcuFault;
      if (s.out.faults.any()) return Refusal::kFeedbackFault;
      return Refusal::kNone;
    case Request::kDisarm:
    case Request::kDisengage:
    case Request::kEstop:
      break;  // always safe to grant where the table allows them
  }
  return Refusal::kNone;
}

RequestReply handle_request(Step& s, Request request) {
  RequestReply reply{request, false, Refusal::kNotAllowedInMode, s.state.mode};
  const bool known = std::find(kRequests.begin(), kRequests.end(), request) != kRequests.end();
  if (known && next_mode(s.state.mode, event_of(request))) {
    reply.reason = guard(s, request);
  }
  if (reply.reason == Refusal::kNone) {
    if (request == Request::kEstop && s.state.mode != Mode::kEngaged &&
        s.state.mode != Mode::kSafeStop) {
      s.state.latched.set(Fault::kEstop);  // e-stop while not actuating: block arming
    }
    if (request == Request::kReset) {
      s.state.latched.clear();
      s.state.foreign_id.reset();
    }
    apply(s, event_of(request));
    reply.accepted = true;
  } else {
    ++s.state.counters.requests_refused;
  }
  reply.mode_after = s.state.mode;
  return reply;
}

detail::ShiftContext shift_context(const Step& s) {
  return {s.state.report ? s.state.report->gear : Gear::kNone, s.state.standstill,
          s.state.brake_on_bus_mps2};
}

Actuation engaged_actuation(Step& s) {
  const Limits& l = s.limits;
  const Actuation& last = s.state.last_sent;
  const Command cmd = s.state.last_command.value_or(Command{});  // fresh: always present here
  ClampLog log(&s.out, &s.state.counters);
  Actuation a;
  a.enable = true;
  a.steer_angle_rad =
      detail::limit_steer(l, cmd.steer_angle_rad, last.steer_angle_rad, s.speed_mps, s.dt_s, log);
  const detail::AccelBounds bounds{speed_cap(s), l.jerk_up_max_mps3, l.jerk_down_max_mps3};
  a.accel_mps2 =
      detail::limit_accel(l, bounds, cmd.accel_mps2, last.accel_mps2, s.speed_mps, s.dt_s, log);
  a.brake_decel_mps2 =
      detail::limit_brake(l, cmd.brake_decel_mps2, last.brake_decel_mps2, s.dt_s, log);
  const Gear target = cmd.gear == Gear::kNone ? last.gear : cmd.gear;
  a.gear = detail::limit_gear(l, target, last, shift_context(s), a, log);
  return a;
}

// Never brake less than before the stop (see detail::safe_stop_longitudinal), hold the
// steering, hold the brake at standstill, then ask for Park. These are the core's own targets,
// so nothing is logged as a clamp.
Actuation safe_stop_actuation(Step& s) {
  const Limits& l = s.limits;
  const Actuation& last = s.state.last_sent;
  ClampLog log = ClampLog::silent();
  Actuation a;
  a.enable = true;
  a.steer_angle_rad =
      detail::limit_steer(l, last.steer_angle_rad, last.steer_angle_rad, s.speed_mps, s.dt_s, log);
  const detail::Longitudinal lon =
      detail::safe_stop_longitudinal(l, last, s.state.standstill, s.dt_s);
  a.accel_mps2 = lon.accel_mps2;
  a.brake_decel_mps2 = lon.brake_decel_mps2;
  const bool park_due =
      s.state.standstill && s.now_ns - s.state.standstill_since_ns >= l.park_after_standstill_ns;
  a.gear =
      detail::limit_gear(l, park_due ? Gear::kPark : last.gear, last, shift_context(s), a, log);
  return a;
}

Actuation actuation_for_mode(Step& s) {
  switch (s.state.mode) {
    case Mode::kEngaged:
      return engaged_actuation(s);
    case Mode::kSafeStop:
      return safe_stop_actuation(s);
    case Mode::kStandby:
    case Mode::kArmed:
    case Mode::kFault:
      break;
  }
  return disabled(s.state);
}

// Torque-steered profiles: the EPS torque for this step's limited angle. A new value only on
// steps that send a torque frame (the rate limits are per frame, as panda checks them); the
// last sent torque held in between. Pure in the step's inputs, so re-encoding cannot advance it.
double steer_torque(const Step& s, const Actuation& a) {
  const std::optional<SteerTorqueLimits>& limits = s.limits.steer_torque;
  if (!limits || !a.enable) return 0.0;
  const double last = s.state.last_sent.steer_torque;
  const auto divider = static_cast<std::uint64_t>(limits->frame_period_ns / s.config.period_ns);
  if (s.state.cycle % divider != 0) return last;
  return detail::limit_steer_torque(*limits, a.steer_angle_rad,
                                    s.state.report.value_or(VehicleReport{}), last);
}

void finish_actuation(Step& s, Actuation a) {
  a.brake_hold =
      a.enable && s.state.standstill && a.brake_decel_mps2 >= s.limits.brake_hold_decel_mps2;
  a.steer_torque = steer_torque(s, a);
  s.out.actuation = a;
}

bool tx_violation(FaultSet faults) {
  return faults.has(Fault::kTxNotWhitelisted) || faults.has(Fault::kTxOverflow) ||
         faults.has(Fault::kTxMismatch) || faults.has(Fault::kTxRate);
}

void encode(Step& s) {
  s.out.frames.clear();
  s.state.tx = s.tx_before;  // a re-encode replaces the frames: their times and values too
  s.state.brake_on_bus_mps2 = s.brake_on_bus_before;
  if (s.config.encoder == nullptr) return;
  CheckedSink sink(s.config, s.out.actuation, s.out, s.state.counters, s.state.tx,
                   s.state.brake_on_bus_mps2, s.now_ns);
  s.config.encoder->encode(s.out.actuation, TxTick{s.now_ns, s.state.cycle}, sink);
}

}  // namespace

StepResult step(const Config& config, const State& previous, const Inputs& inputs, TimeNs now_ns) {
  StepResult result{previous, {}};
  Step s{config, config.limits, result.state, result.outputs, now_ns};
  s.tx_before = previous.tx;
  s.brake_on_bus_before = previous.brake_on_bus_mps2;
  State& state = result.state;
  Outputs& out = result.outputs;

  // 1. Time. Rates use min(actual, nominal period): a late step never allows a bigger jump.
  if (state.started && now_ns < state.last_step_ns) out.faults.set(Fault::kClockBackwards);
  const TimeNs dt_ns = state.started
                           ? std::clamp(now_ns - state.last_step_ns, TimeNs{0}, config.period_ns)
                           : TimeNs{0};
  s.dt_s = static_cast<double>(dt_ns) * 1e-9;
  state.started = true;
  state.last_step_ns = now_ns;
  ++state.counters.steps;
  state.counters.deadline_overruns += inputs.deadline_overruns;

  // 2. Feedback.
  if (inputs.report) state.report = inputs.report;
  for (const RxEvent& event : inputs.rx_events) {
    detail::check_rx_event(config, state, event, now_ns, out.faults);
  }
  const bool all_rx_seen = detail::check_rx_lag(config, state, now_ns, out.faults);
  out.feedback_complete = all_rx_seen && state.report;
  if (state.report && state.report->dbw_fault) out.faults.set(Fault::kEcuFault);
  check_bus_and_ecu(s, inputs);
  s.speed_mps = plausible_speed(s, inputs);
  state.plausible_speed_mps = s.speed_mps;
  out.plausible_speed_mps = s.speed_mps;
  const bool standstill = state.report && s.speed_mps <= config.limits.standstill_speed_mps;
  if (standstill && !state.standstill) state.standstill_since_ns = now_ns;
  state.standstill = standstill;
  out.standstill_ns = standstill ? now_ns - state.standstill_since_ns : 0;
  out.override_active = override_active(config.limits, state.report);

  // 3. Command (a rejected one leaves the watchdog running on the last good one).
  if (inputs.command) take_command(s, *inputs.command);
  if (state.last_command) {
    out.command_age_ns = now_ns - state.last_command->stamp_ns;
    out.command_fresh = command_fresh(s, inputs);
  }

  // 4. Health.
  update_health(s, inputs.health);

  // 5. Automatic events, most severe first.
  state.latched.merge(out.faults);
  if (out.faults.any()) apply(s, Event::kFaultDetected);
  if (out.override_active) apply(s, Event::kOverride);
  if (!out.command_fresh) apply(s, Event::kCommandTimeout);
  if (out.health_reaction == HealthReaction::kSafeStop) apply(s, Event::kHealthSafeStop);
  if (state.mode == Mode::kSafeStop && standstill && state.last_sent.gear == Gear::kPark &&
      state.report->gear == Gear::kPark) {
    apply(s, Event::kStopComplete);
  }

  // 6. Operator requests, in order.
  const std::size_t handled = std::min(inputs.requests.size(), kMaxRequestsPerStep);
  for (std::size_t i = 0; i < handled; ++i) {
    out.replies.push_back(handle_request(s, inputs.requests[i]));
  }
  state.counters.requests_refused += inputs.requests.size() - handled;

  // 7. Actuation. 8. Frames; a whitelist or rate violation or a frame that does not say the
  // actuation faults at once and the step is re-encoded disabled, so no frame of the offending
  // actuation leaves (and the disabled frames pass the same checks: one that would leave too
  // soon or still mismatches is dropped too).
  finish_actuation(s, actuation_for_mode(s));
  encode(s);
  if (tx_violation(out.faults)) {
    state.latched.merge(out.faults);
    apply(s, Event::kFaultDetected);
    finish_actuation(s, disabled(state));
    encode(s);
  }
  state.last_sent = out.actuation;
  ++state.cycle;
  return result;
}

}  // namespace zeus::safety
