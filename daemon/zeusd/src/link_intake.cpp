#include "zeus/daemon/link_intake.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <utility>

#include "zeus/daemon/bus_recorder.hpp"
#include "zeus/daemon/command_stamp.hpp"
#include "zeus/daemon/event_loop.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/interface/text.hpp"
#include "zeus/safety/core.hpp"

namespace zeus::daemon {

LinkIntake::LinkIntake(link::DaemonLink& link, const ShutdownSequencer& shutdown,
                       RequestInbox& inbox, StepLog& log)
    : link_(link), shutdown_(shutdown), inbox_(inbox), log_(log) {}

LinkIntake::Taken LinkIntake::take(std::int64_t step_ns, safety::Mode mode,
                                   std::vector<PendingRequest>& requests) {
  link_.tick();
  const std::size_t room =
      safety::kMaxRequestsPerStep - std::min(requests.size(), safety::kMaxRequestsPerStep);
  link::LinkInputs in = link_.take_inputs(room);
  Taken taken;
  taken.lease = in.lease;
  if (auto& authorized = in.command) {
    const ClockPair now{hal::monotonic_ns(), hal::realtime_ns()};
    authorized->command.stamp_ns =
        command_stamp_mono({.received_mono_ns = authorized->command.stamp_ns,
                            .sender_stamp_wall_ns = authorized->sender_stamp_wall_ns,
                            .now = now,
                            .previous_stamp_ns = last_command_stamp_ns_,
                            .step_ns = step_ns});
    last_command_stamp_ns_ = authorized->command.stamp_ns;
    taken.command = authorized->command;
  }
  for (auto& request : in.requests) {
    if (shutdown_.stopping() && !ShutdownSequencer::allowed_while_stopping(request.request)) {
      link_.refuse(request, "zeusd is shutting down", mode);
      continue;
    }
    requests.push_back({request.request, std::move(request), std::nullopt, ""});
  }
  take_events(mode);
  report_dropped_requests();
  return taken;
}

void LinkIntake::take_events(safety::Mode mode) {
  for (const auto& event : link_.take_events()) {
    // The detail may quote a remote participant (its commander name): escaped, one line.
    log_.info("link_event kind={} participant={} detail=\"{}\"{}", link::to_string(event.kind),
              interface::printable(event.participant), interface::printable(event.detail),
              event.repeats > 1 ? fmt::format(" repeats={}", event.repeats) : std::string());
    // The commander vanished (process died, network down): don't wait for the command
    // timeout to notice, start the safe stop now (at the next step: this one is decided).
    // ARMED is its readiness to take the car: nobody else inherits it, the car disarms.
    if (event.kind == link::LinkEvent::Kind::kLeaseLost &&
        event.lease_end != link::LeaseEnd::kReleased) {
      if (mode == safety::Mode::kEngaged) {
        inbox_.inject(safety::Request::kDisengage, "commander lost");
      } else if (mode == safety::Mode::kArmed) {
        inbox_.inject(safety::Request::kDisarm, "commander lost");
      }
    }
  }
}

// Requests dropped by the link (a sender over its rate or queue bound): once a second at most,
// so a flood costs one line, not one per request.
void LinkIntake::report_dropped_requests() {
  const std::int64_t now = hal::monotonic_ns();
  if (now < next_drop_report_ns_) return;
  const std::uint64_t dropped = link_.stats().requests_dropped;
  if (dropped == requests_dropped_logged_) return;
  log_.warn(
      "requests_dropped count={} total={} (a participant over its request rate or with "
      "too many waiting)",
      dropped - requests_dropped_logged_, dropped);
  requests_dropped_logged_ = dropped;
  next_drop_report_ns_ = now + 1'000'000'000;
}

}  // namespace zeus::daemon
