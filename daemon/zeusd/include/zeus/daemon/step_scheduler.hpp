// When the control loop steps. Pure (times are passed in), so the timing rules are unit-tested
// without sleeping.
//
// Periodic: every period on an absolute schedule, so steps never drift and a late one is
// reported as skipped deadlines rather than silently shifting the schedule.
//
// On command (profiles whose ECU takes cyclic-and-on-event frames): a fresh command also pulls
// the next step in to the moment it arrives, so its frames reach the bus after the DDS hop
// instead of up to a period later. Two rules keep the bus and the loop sane:
//   - a pulled-in step comes no sooner than half a period after the previous step (a client
//     sending faster than the loop gets its newest command stepped at most at twice the loop's
//     rate);
//   - after a step that carried a fresh command the periodic fallback waits a period and a
//     quarter, not one period: a client sending at the loop's rate then locks the loop to its
//     own cadence (each command arrives just before the fallback and is stepped at once)
//     instead of racing the fallback tick and losing half its commands to it.
// The fallback keeps frames flowing (and the safety core judging time) when commands stop.
//
// No two steps of any kind (periodic, pulled in, late, the command watchdog's) start closer
// than half a period: the safety core faults a command frame sooner than its message's minimum
// interval (by default half its cycle), and a message sent every n-th step is then at least
// n half periods apart.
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
  // A step started at now_ns, the time the safety core is given (every step: also the command
  // watchdog's, which the scheduler does not begin): later steps keep the gap from it.
  void started(std::int64_t now_ns);
  // The soonest any step may start: half a period after the previous one.
  std::int64_t earliest_ns() const;

 private:
  std::int64_t period_ns_;
  bool step_on_command_;
  std::int64_t deadline_ns_;
  std::int64_t nominal_ns_;  // the fallback's grid point (deadline_ns_ may be pushed past it)
  bool pulled_in_ = false;
  std::int64_t step_started_ns_ = 0;
  std::int64_t step_deadline_ns_ = 0;
  bool stepped_ = false;  // a step has started (step_started_ns_ is valid)
};

}  // namespace zeus::daemon
