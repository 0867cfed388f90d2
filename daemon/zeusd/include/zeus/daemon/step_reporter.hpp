// What a step tells people and clients: its log lines (transition, feedback complete, faults,
// a rejected command), the vehicle state (every step) and the supervisor status (20 Hz, and at
// once on a transition or a change of feedback_complete) on the DDS link, and the periodic
// status line (log and systemd STATUS=). Not thread-safe: every call under the step mutex.
#pragma once

#include <cstdint>

#include "zeus/daemon/bus_port.hpp"
#include "zeus/daemon/bus_recorder.hpp"
#include "zeus/daemon/config.hpp"
#include "zeus/daemon/deadline_monitor.hpp"
#include "zeus/daemon/sensor_hub.hpp"
#include "zeus/daemon/status_report.hpp"
#include "zeus/daemon/step_log.hpp"
#include "zeus/daemon/systemd_notifier.hpp"
#include "zeus/link/daemon_link.hpp"
#include "zeus/safety/core.hpp"

namespace zeus::daemon {

class StepReporter {
 public:
  // Where the figures come from and where the reports go; all must outlive the reporter.
  struct Sources {
    const DaemonConfig& config;
    const safety::Config& safety;
    const BusPort& bus;
    const BusRecorder& recorder;
    const DeadlineMonitor& monitor;
    SensorHub& sensors;
    link::DaemonLink* link;  // null: the link is disabled
    SystemdNotifier& notifier;
    StepLog& log;
  };
  explicit StepReporter(Sources sources) : in_(sources) {}

  // After a step: `before` is the mode it started in, `state` and `outputs` what it decided.
  void report(safety::Mode before, const safety::State& state, const safety::Outputs& outputs,
              std::int64_t now_ns);

 private:
  Sources in_;
  StatusReport status_;
  bool feedback_complete_ = false;
  std::int64_t next_status_ns_ = 0;
  std::int64_t next_supervisor_ns_ = 0;
};

}  // namespace zeus::daemon
