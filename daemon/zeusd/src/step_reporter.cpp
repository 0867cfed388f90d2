#include "zeus/daemon/step_reporter.hpp"

#include <string>

#include "zeus/vehicle/gear.hpp"

namespace zeus::daemon {

void StepReporter::report(safety::Mode before, const safety::State& state,
                          const safety::Outputs& outputs, std::int64_t now_ns) {
  StepLog& log = in_.log;
  if (outputs.transition) {
    // The last command's sequence lets a reader match the transition to the client's own
    // send log (e.g. "how long after the last command did the safe stop start").
    const std::uint64_t last_sequence = state.last_command ? state.last_command->sequence : 0;
    log.info("transition from={} to={} event={} last_command_sequence={} command_age_ms={:.2f}",
             safety::to_string(before), safety::to_string(state.mode),
             safety::to_string(outputs.transition->event), last_sequence,
             static_cast<double>(outputs.command_age_ns) / 1e6);
  }
  status_.observe(outputs, state);
  if (outputs.feedback_complete && !feedback_complete_) {
    // Arm is refused until this line: scripts and tests wait for it instead of guessing.
    log.info("feedback_complete report_messages={}", in_.safety.rx.size());
    // zeusd starting beside a moving car commands nothing: a driver drives it, or a previous
    // supervisor died while engaged and only the ECU's own command timeout acts. Said loudly,
    // since a client that commanded the old one is now refused.
    if (outputs.plausible_speed_mps > in_.safety.limits.standstill_speed_mps) {
      const auto& report = in_.bus.report();
      log.warn(
          "started_while_moving speed_mps={:.2f} gear={} dbw_enabled={} mode={} reason=\"the car "
          "moves and zeusd commands nothing; a client must arm and engage again\"",
          outputs.plausible_speed_mps, vehicle::to_string(report.gear), report.dbw_enabled,
          safety::to_string(state.mode));
    }
  }
  // Published at once when it changes: clients waiting to arm should not wait a status period.
  const bool feedback_changed = outputs.feedback_complete != feedback_complete_;
  feedback_complete_ = outputs.feedback_complete;
  if (outputs.faults.any()) log.error("faults {}", status_.fault_names(outputs.faults));
  if (outputs.rejected) {
    log.warn("command_rejected field={} value={} sequence={}",
             safety::to_string(outputs.rejected->field), outputs.rejected->value,
             outputs.rejected->sequence);
  }
  if (in_.link) {
    in_.link->publish_vehicle_state(status_.vehicle_state(in_.bus.report(), outputs));
    if (now_ns >= next_supervisor_ns_ || outputs.transition || feedback_changed) {
      in_.link->publish_status(status_.supervisor(state, outputs, in_.safety.limits,
                                                  in_.sensors.snapshot(now_ns, log), now_ns));
      next_supervisor_ns_ = now_ns + 50'000'000;  // 20 Hz, plus every transition
    }
  }
  if (now_ns >= next_status_ns_) {
    const std::string line = status_.line(state, outputs, in_.monitor.stats(), in_.bus.counters(),
                                          in_.bus.tx_failures(), in_.recorder.active());
    log.info("status {}", line);
    in_.notifier.status(line);
    next_status_ns_ = now_ns + static_cast<std::int64_t>(in_.config.status_period_s * 1e9);
  }
}

}  // namespace zeus::daemon
