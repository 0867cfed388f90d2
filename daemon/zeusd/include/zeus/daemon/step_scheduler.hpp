// When the control loop steps. Pure (times are passed in), so the timing rules are unit-tested
// without sleeping.
//
// Periodic: every period on an absolute schedule, so steps never drift and a late one is
// reported as skipped deadlines rather than silently shifting the schedule.
//
// On command (profiles whose ECU takes cyclic-and-on-event frames): a fresh command also pulls
// the next step in to the moment it arrives, so its frames reach the bus after the DDS hop
// instead of up to a period later. Two rules keep the bus and the loop sane:
//   - a pulled-in step comes no sooner than half a period after the previous pulled-in step
//     (a client sending faster than the loop gets its newest command stepped at most at twice
//     the loop's rate); right after a periodic step it comes at once;
//   - after a step that carried a fresh command the periodic fallback waits a period and a
//     quarter, not one period: a client sending at the loop's rate then locks the loop to its
//     own cadence (each command arrives just before the fallback and is stepped at once)
//     instead of racing the fallback tick and losing half its commands to it.
// The fallback keeps frames flowing (and the safety core judging time) when commands stop.
#pragma once

#include <cstdint>

namespace zeus::daemon {

struct ScheduledStep {
  std::int64_t deadline_ns = 0;   // when the step was due (the arrival time if pulled in)
  std::uint64_t expirations = 1;  // > 1: that many - 1 periodic deadlines were skipped
  bool pulled_in = false;         // due to an arrival, not the periodic fallback
};

class StepScheduler {
 public:
  StepScheduler(std::int64_t period_ns, bool step_on_command, std::int64_t start_ns);

  // The next time the loop must step (CLOCK_MONOTONIC).
  std::int64_t deadline_ns() const { return deadline_ns_; }
  bool due(std::int64_t now_ns) const { return now_ns >= deadline_ns_; }

  // Something arrived for the core (a command, a request); pulls the deadline in when allowed.
  // Returns true if the deadline moved.
  bool arrival(std::int64_t now_ns);
  // The loop starts the due step now.
  ScheduledStep begin(std::int64_t now_ns);
  // The step has run; carried_command: it consumed a fresh command (decides the fallback).
  void end(bool carried_command);

 private:
  std::int64_t period_ns_;
  bool step_on_command_;
  std::int64_t deadline_ns_;
  bool pulled_in_ = false;
  std::int64_t step_started_ns_ = 0;
  std::int64_t step_deadline_ns_ = 0;
  bool last_pulled_in_ = false;  // the previous step was pulled in (false before the first)
};

}  // namespace zeus::daemon
