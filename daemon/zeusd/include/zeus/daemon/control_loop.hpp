// zeusd's control loop: when to step, and what one step does.
//
// When: StepScheduler's deadlines (the step timer), at once on an arrival when the scheduler
// allows it, and one extra step when the newest command would time out between two ticks (the
// command watchdog's timer), so the safe stop starts at the timeout, not up to a period later.
//
// One step (step()): read the bus, take zeusd's own and the local socket's requests and the
// link's command and requests, snapshot driver health; run the safety core; send exactly the
// frames it returned; answer the requests; report; time the step against its deadline (the
// overruns go to the core next step, the systemd watchdog is petted only while healthy); exit
// once a shutdown has brought the car to a stop.
//
// Not thread-safe: every call under the daemon's step mutex (the loop's thread, or a Cyclone
// thread stepping a command on arrival). Nothing here logs directly: lines go to the StepLog,
// written once the mutex is released.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "zeus/daemon/bus_port.hpp"
#include "zeus/daemon/bus_recorder.hpp"
#include "zeus/daemon/config.hpp"
#include "zeus/daemon/deadline_monitor.hpp"
#include "zeus/daemon/event_loop.hpp"
#include "zeus/daemon/link_intake.hpp"
#include "zeus/daemon/local_stop_server.hpp"
#include "zeus/daemon/request_inbox.hpp"
#include "zeus/daemon/sensor_hub.hpp"
#include "zeus/daemon/shutdown_sequencer.hpp"
#include "zeus/daemon/step_log.hpp"
#include "zeus/daemon/step_reporter.hpp"
#include "zeus/daemon/step_scheduler.hpp"
#include "zeus/daemon/systemd_notifier.hpp"
#include "zeus/link/daemon_link.hpp"
#include "zeus/safety/core.hpp"

namespace zeus::daemon {

class ControlLoop {
 public:
  // What the loop is wired to (owned by the daemon, all outliving the loop).
  struct Parts {
    const DaemonConfig& config;
    const safety::Config& safety;
    BusPort& bus;
    BusRecorder& recorder;
    SensorHub& sensors;
    link::DaemonLink* link;       // null: the link is disabled
    LocalStopServer* local_stop;  // null: no local stop socket
    ShutdownSequencer& shutdown;
    SystemdNotifier& notifier;
    StepLog& log;
  };
  explicit ControlLoop(Parts parts);

  // Starts the schedule: the first step a period after now_ns. `step_on_command`: an arrival
  // may pull the next step in (the profile's tx_timing is on_command and the link is on).
  void start(bool step_on_command, std::int64_t now_ns);
  int step_timer_fd() const { return step_timer_.fd(); }
  int watchdog_timer_fd() const { return watchdog_timer_.fd(); }

  void on_step_timer();
  void on_watchdog_timer();
  // A command or request for the core arrived: step now if the scheduler allows it, else at
  // the deadline.
  void on_arrival();
  // A request from the local stop socket, answered there after the step that decides it.
  void on_local_request(safety::Request request, const LocalStopRequest& from);
  // zeusd's own stop request, first in the next step.
  void inject(safety::Request request, std::string why) { inbox_.inject(request, std::move(why)); }

  safety::Mode mode() const { return state_.mode; }
  // The shutdown is complete (or timed out): the daemon may exit with exit_code(). Any thread.
  bool finished() const { return finished_; }
  int exit_code() const { return exit_code_; }

 private:
  void step_or_wait(std::int64_t now_ns);
  void scheduled_step(std::int64_t now_ns);
  void arm_watchdog(std::int64_t next_tick_ns);
  // One pass of read, decide, send. Returns whether it consumed a fresh command.
  bool step(std::int64_t deadline_ns, std::uint64_t expirations, bool watchdog_step);
  void after_step(const TickTiming& timing, bool watchdog_step, const safety::Outputs& outputs);

  Parts parts_;
  safety::State state_;
  RequestInbox inbox_;
  std::optional<LinkIntake> link_;
  DeadlineMonitor monitor_;
  WatchdogGate gate_;
  StepReporter reporter_;
  std::optional<StepScheduler> scheduler_;
  OneShotTimer step_timer_;
  OneShotTimer watchdog_timer_;
  std::int64_t watched_command_ns_ = 0;  // the command the watchdog timer is armed for
  std::uint32_t overruns_to_report_ = 0;
  std::atomic<bool> finished_ = false;
  int exit_code_ = 0;
};

}  // namespace zeus::daemon
