#include "zeus/daemon/step_scheduler.hpp"

#include <algorithm>
#include <stdexcept>

namespace zeus::daemon {

StepScheduler::StepScheduler(std::int64_t period_ns, bool step_on_command, std::int64_t start_ns)
    : period_ns_(period_ns),
      step_on_command_(step_on_command),
      deadline_ns_(start_ns + period_ns),
      nominal_ns_(deadline_ns_) {
  if (period_ns <= 0) throw std::invalid_argument("StepScheduler: period must be positive");
}

std::int64_t StepScheduler::earliest_ns() const {
  return stepped_ ? step_started_ns_ + period_ns_ / 2 : 0;
}

bool StepScheduler::arrival(std::int64_t now_ns) {
  if (!step_on_command_) return false;
  // Every step keeps the gap, also right after a fallback step: the safety core faults a
  // command frame sooner than its minimum interval (half its cycle), so two steps never come
  // closer than half a period. The price: a command right after a fallback step waits for it.
  const std::int64_t wanted = std::max(now_ns, earliest_ns());
  if (wanted >= deadline_ns_) return false;
  deadline_ns_ = wanted;
  pulled_in_ = true;
  return true;
}

ScheduledStep StepScheduler::begin(std::int64_t now_ns) {
  // Deadlines that passed while the loop was away count as skipped, as a periodic timerfd's
  // expiration count would; the step serves the latest of them. A fallback step pushed out to
  // keep the gap is due on its grid point (so the grid does not drift).
  const std::int64_t due_ns = pulled_in_ ? deadline_ns_ : nominal_ns_;
  const std::int64_t late_ns = std::max<std::int64_t>(0, now_ns - due_ns);
  const auto skipped = static_cast<std::uint64_t>(late_ns / period_ns_);
  ScheduledStep step;
  step.deadline_ns = due_ns + static_cast<std::int64_t>(skipped) * period_ns_;
  step.expirations = 1 + skipped;
  step.pulled_in = pulled_in_;
  step_deadline_ns_ = step.deadline_ns;
  step_started_ns_ = now_ns;
  stepped_ = true;
  pulled_in_ = false;
  return step;
}

void StepScheduler::end(bool carried_command) {
  const bool lock_to_commands = step_on_command_ && carried_command;
  nominal_ns_ = step_deadline_ns_ + period_ns_ + (lock_to_commands ? period_ns_ / 4 : 0);
  // A late step pushes the next one out to keep the gap; the grid resumes after it.
  deadline_ns_ = std::max(nominal_ns_, earliest_ns());
}

void StepScheduler::started(std::int64_t now_ns) {
  step_started_ns_ = std::max(step_started_ns_, now_ns);
  stepped_ = true;
  deadline_ns_ = std::max(deadline_ns_, earliest_ns());
}

}  // namespace zeus::daemon
