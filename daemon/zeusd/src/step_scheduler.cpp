#include "zeus/daemon/step_scheduler.hpp"

#include <algorithm>
#include <stdexcept>

namespace zeus::daemon {

StepScheduler::StepScheduler(std::int64_t period_ns, bool step_on_command, std::int64_t start_ns)
    : period_ns_(period_ns), step_on_command_(step_on_command), deadline_ns_(start_ns + period_ns) {
  if (period_ns <= 0) throw std::invalid_argument("StepScheduler: period must be positive");
}

bool StepScheduler::arrival(std::int64_t now_ns) {
  if (!step_on_command_) return false;
  // Right after a fallback step a command goes out at once (it may not wait for the gap: a
  // client slower than the loop would then wait up to half a period half the time); after a
  // pulled-in step the next one keeps the gap, which caps the rate at two steps per period.
  const std::int64_t earliest = last_pulled_in_ ? step_started_ns_ + period_ns_ / 2 : now_ns;
  const std::int64_t wanted = std::max(now_ns, earliest);
  if (wanted >= deadline_ns_) return false;
  deadline_ns_ = wanted;
  pulled_in_ = true;
  return true;
}

ScheduledStep StepScheduler::begin(std::int64_t now_ns) {
  // Deadlines that passed while the loop was away count as skipped, as a periodic timerfd's
  // expiration count would; the step serves the latest of them.
  const std::int64_t late_ns = std::max<std::int64_t>(0, now_ns - deadline_ns_);
  const auto skipped = static_cast<std::uint64_t>(late_ns / period_ns_);
  ScheduledStep step;
  step.deadline_ns = deadline_ns_ + static_cast<std::int64_t>(skipped) * period_ns_;
  step.expirations = 1 + skipped;
  step.pulled_in = pulled_in_;
  step_deadline_ns_ = step.deadline_ns;
  step_started_ns_ = now_ns;
  last_pulled_in_ = pulled_in_;
  pulled_in_ = false;
  return step;
}

void StepScheduler::end(bool carried_command) {
  const bool lock_to_commands = step_on_command_ && carried_command;
  deadline_ns_ = step_deadline_ns_ + period_ns_ + (lock_to_commands ? period_ns_ / 4 : 0);
}

}  // namespace zeus::daemon
