// The DDS link's side of each step's inputs: the newest authorised command, stamped for the core
// (command_stamp.hpp), the clients' requests up to the room the step has left (those a shutdown
// does not allow are refused here), the lease in force, and the link's events — logged, and a
// lost commander starts the safe stop. Not thread-safe: every call under the step mutex.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "zeus/daemon/request_inbox.hpp"
#include "zeus/daemon/shutdown_sequencer.hpp"
#include "zeus/daemon/step_log.hpp"
#include "zeus/link/daemon_link.hpp"
#include "zeus/safety/command.hpp"
#include "zeus/safety/types.hpp"

namespace zeus::daemon {

class LinkIntake {
 public:
  // `inbox` takes zeusd's own stop when the commander is lost. All must outlive the intake.
  LinkIntake(link::DaemonLink& link, const ShutdownSequencer& shutdown, RequestInbox& inbox,
             StepLog& log);

  struct Taken {
    std::optional<safety::Command> command;  // the newest accepted since the previous step
    std::uint64_t lease = 0;                 // safety::Inputs::lease
  };
  // `step_ns`: the time the core is given; `mode`: the core's mode before the step. The
  // clients' requests are appended to `requests` (what the step holds already) up to
  // safety::kMaxRequestsPerStep.
  Taken take(std::int64_t step_ns, safety::Mode mode, std::vector<PendingRequest>& requests);

 private:
  void take_events(safety::Mode mode);
  void report_dropped_requests();

  link::DaemonLink& link_;
  const ShutdownSequencer& shutdown_;
  RequestInbox& inbox_;
  StepLog& log_;
  std::int64_t last_command_stamp_ns_ = 0;
  std::uint64_t requests_dropped_logged_ = 0;
  std::int64_t next_drop_report_ns_ = 0;
};

}  // namespace zeus::daemon
