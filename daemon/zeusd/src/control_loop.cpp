#include "zeus/daemon/control_loop.hpp"

#include <algorithm>

#include "zeus/hal/clock.hpp"

namespace zeus::daemon {

ControlLoop::ControlLoop(Parts parts)
    : parts_(parts),
      inbox_(parts.link, parts.local_stop, parts.log),
      monitor_(parts.config.control_period_ns()),
      reporter_({parts.config, parts.safety, parts.bus, parts.recorder, monitor_, parts.sensors,
                 parts.link, parts.notifier, parts.log}) {
  if (parts.link) link_.emplace(*parts.link, parts.shutdown, inbox_, parts.log);
  gate_.period_ns = parts.config.control_period_ns();
  gate_.max_overrun_streak = parts.config.overrun_streak_unhealthy;
}

void ControlLoop::start(bool step_on_command, std::int64_t now_ns) {
  scheduler_.emplace(parts_.config.control_period_ns(), step_on_command, now_ns);
  step_timer_.arm_at(scheduler_->deadline_ns());
}

bool ControlLoop::step(std::int64_t deadline_ns, std::uint64_t expirations, bool watchdog_step) {
  const std::int64_t started_ns = hal::monotonic_ns();
  scheduler_->started(started_ns);  // the next step keeps half a period from the core's now

  // Inputs: the bus; zeusd's own stops first, then the local socket's and the link's requests
  // (stops first), at most what the core takes; the newest command; driver health.
  parts_.bus.drain();
  std::vector<PendingRequest> taken = inbox_.take();
  const LinkIntake::Taken from_link =
      link_ ? link_->take(started_ns, state_.mode, taken) : LinkIntake::Taken{};
  std::vector<safety::Request> requests;
  requests.reserve(taken.size());
  for (const auto& t : taken) requests.push_back(t.request);
  const std::vector<hal::DriverHealth> health = parts_.sensors.snapshot(started_ns, parts_.log);
  safety::Inputs inputs;
  inputs.command = from_link.command;
  inputs.requests = requests;
  inputs.lease = from_link.lease;
  inputs.health = health;
  inputs.deadline_overruns = overruns_to_report_;
  parts_.bus.fill(inputs);

  const safety::StepResult result = safety::step(parts_.safety, state_, inputs, started_ns);
  const safety::Mode before = state_.mode;
  state_ = result.state;
  parts_.bus.end_step();
  overruns_to_report_ = 0;

  parts_.bus.send(result.outputs, parts_.log);
  // The gap to the next step counts from when these frames went out, not only from the
  // core's now: a step preempted before its sends would otherwise put its frames closer to
  // the next step's on the wire than the core allowed (seen under load: 0.23 ms at 1 kHz).
  scheduler_->started(hal::monotonic_ns());
  inbox_.answer(taken, result.outputs);
  reporter_.report(before, state_, result.outputs, started_ns);
  if (const auto failed = parts_.recorder.flush()) {
    parts_.log.error("recording_failed reason=\"{}\"", *failed);
  }

  after_step({deadline_ns, started_ns, hal::monotonic_ns(), expirations}, watchdog_step,
             result.outputs);
  return from_link.command.has_value();
}

// The step's timing (overruns go to the core next step: this one is decided), the systemd
// watchdog, and the end of a shutdown.
void ControlLoop::after_step(const TickTiming& timing, bool watchdog_step,
                             const safety::Outputs& outputs) {
  StepLog& log = parts_.log;
  if (watchdog_step) {
    log.info("watchdog_step command_age_ms={:.2f}",
             static_cast<double>(outputs.command_age_ns) / 1e6);
  } else if (monitor_.record(timing)) {
    overruns_to_report_ +=
        static_cast<std::uint32_t>(timing.expirations > 1 ? timing.expirations - 1 : 1);
  }
  if (gate_.healthy(monitor_.stats(), timing.finished_ns)) {
    parts_.notifier.pet_watchdog(timing.finished_ns);
  }

  if (parts_.shutdown.may_exit(state_.mode, timing.finished_ns)) {
    if (parts_.shutdown.timed_out()) {
      log.critical("shutdown_timeout mode={} timeout_s={} reason=\"car not stopped in time\"",
                   safety::to_string(state_.mode), parts_.config.shutdown_timeout_s);
      exit_code_ = 1;
    } else {
      log.info("shutdown_complete mode={}", safety::to_string(state_.mode));
    }
    finished_ = true;
  }
}

// ---- when to step ---------------------------------------------------------------------------

void ControlLoop::on_step_timer() {
  if (step_timer_.consume()) step_or_wait(hal::monotonic_ns());
}

// On a Cyclone receive thread for a command or a DDS request: stepping right there gets the
// command to the bus after the DDS hop instead of at the next period, without waking the
// loop's thread first.
void ControlLoop::on_arrival() {
  const std::int64_t now = hal::monotonic_ns();
  if (scheduler_->arrival(now)) step_or_wait(now);
}

// First in the next step (pulled in at once where the profile steps on arrival).
void ControlLoop::on_local_request(safety::Request request, const LocalStopRequest& from) {
  inbox_.add_local(request, from);
  on_arrival();
}

void ControlLoop::step_or_wait(std::int64_t now_ns) {
  if (scheduler_->due(now_ns)) {
    scheduled_step(now_ns);
  } else {
    step_timer_.arm_at(scheduler_->deadline_ns());
  }
}

void ControlLoop::scheduled_step(std::int64_t now_ns) {
  const ScheduledStep scheduled = scheduler_->begin(now_ns);
  const bool carried_command = step(scheduled.deadline_ns, scheduled.expirations, false);
  scheduler_->end(carried_command);
  step_timer_.arm_at(scheduler_->deadline_ns());
  arm_watchdog(scheduler_->deadline_ns());
}

// The command watchdog fires between two ticks: step once more right then, so the safe stop
// starts at timeout + wake-up latency instead of up to one period later. Only when the newest
// command is still the one that timed out (a new one re-arms the timer).
void ControlLoop::on_watchdog_timer() {
  if (!watchdog_timer_.consume()) return;
  if (state_.mode != safety::Mode::kEngaged || !state_.last_command ||
      state_.last_command->stamp_ns != watched_command_ns_) {
    return;
  }
  step(hal::monotonic_ns(), 1, true);
  arm_watchdog(scheduler_->deadline_ns());
}

void ControlLoop::arm_watchdog(std::int64_t next_tick_ns) {
  if (state_.mode != safety::Mode::kEngaged || !state_.last_command) {
    if (watchdog_timer_.armed()) watchdog_timer_.cancel();
    return;
  }
  // Never sooner than half a period after the previous step (the core's TX rate check).
  const std::int64_t expiry_ns =
      std::max(state_.last_command->stamp_ns + parts_.safety.limits.command_timeout_ns + 1,
               scheduler_->earliest_ns());
  if (expiry_ns >= next_tick_ns) {  // the regular tick comes first and will see it
    if (watchdog_timer_.armed()) watchdog_timer_.cancel();
    return;
  }
  watched_command_ns_ = state_.last_command->stamp_ns;
  watchdog_timer_.arm_at(expiry_ns);
}

}  // namespace zeus::daemon
