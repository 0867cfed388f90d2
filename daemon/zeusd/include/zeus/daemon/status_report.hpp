// Turns the safety core's state and outputs into what people and clients read: the one-line
// status log (and systemd STATUS=), the DDS vehicle-state and supervisor-status inputs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "zeus/can/can_bus.hpp"
#include "zeus/daemon/deadline_monitor.hpp"
#include "zeus/interface/messages.hpp"
#include "zeus/link/daemon_link.hpp"
#include "zeus/safety/core.hpp"

namespace zeus::daemon {

class StatusReport {
 public:
  // Accumulates counters that outputs only carry per step (clamp events).
  void observe(const safety::Outputs& outputs, const safety::State& state);

  std::string fault_names(safety::FaultSet faults) const;

  // `stamp` fields are filled with the current wall-clock time.
  interface::VehicleState vehicle_state(const safety::VehicleReport& report,
                                        const safety::Outputs& outputs) const;
  link::StatusInputs supervisor(const safety::State& state, const safety::Outputs& outputs,
                                const safety::Limits& limits,
                                std::vector<hal::DriverHealth> sensors, std::int64_t now_ns) const;
  std::string line(const safety::State& state, const safety::Outputs& outputs,
                   const LoopStats& loop, const can::CanCounters& bus, std::uint64_t tx_failures,
                   bool recording) const;

  std::uint64_t clamp_events() const { return clamp_events_; }

 private:
  std::uint64_t clamp_events_ = 0;
};

}  // namespace zeus::daemon
