#include "zeus/daemon/status_report.hpp"

#include <fmt/format.h>

#include "zeus/hal/clock.hpp"
#include "zeus/interface/text.hpp"
#include "zeus/interface/time.hpp"
#include "zeus/link/wire_codes.hpp"

namespace zeus::daemon {

namespace {
// The frame_id every vehicle-state sample carries (REP 105 body frame).
const std::string kBaseLink = "base_link";
}  // namespace

void StatusReport::observe(const safety::Outputs& outputs, const safety::State&) {
  clamp_events_ += outputs.clamps.size();
}

std::string StatusReport::fault_names(safety::FaultSet faults) const {
  std::string names;
  for (int i = 0; i < safety::kFaultCount; ++i) {
    const auto fault = static_cast<safety::Fault>(i);
    if (!faults.has(fault)) continue;
    if (!names.empty()) names += ',';
    names += safety::to_string(fault);
  }
  return names.empty() ? "none" : names;
}

interface::VehicleState StatusReport::vehicle_state(const safety::VehicleReport& report,
                                                    const safety::Outputs& outputs) const {
  interface::VehicleState state {};
  state.header.stamp = interface::to_time(hal::realtime_ns());
  interface::set_text(state.header.frame_id, kBaseLink);
  state.speed_mps = report.speed_mps;
  state.steer_rad = report.steer_angle_rad;
  state.steer_rate_radps = report.steer_rate_radps;
  state.gear = link::to_wire(report.gear);
  state.throttle_fraction = report.accel_pedal;
  state.brake_fraction = report.brake_pedal;
  for (std::size_t i = 0; i < 4; ++i) state.wheel_speed_mps[i] = report.wheel_speed_mps[i];
  state.bywire_enabled = report.dbw_enabled;
  state.bywire_fault = report.dbw_fault;
  state.driver_override = outputs.override_active;
  return state;
}

link::StatusInputs StatusReport::supervisor(const safety::State& state,
                                            const safety::Outputs& outputs,
                                            const safety::Limits& limits,
                                            std::vector<hal::DriverHealth> sensors,
                                            std::int64_t now_ns) const {
  link::StatusInputs in;
  in.mode = state.mode;
  safety::FaultSet faults = state.latched;
  faults.merge(outputs.faults);
  for (int i = 0; i < safety::kFaultCount; ++i) {
    const auto fault = static_cast<safety::Fault>(i);
    if (faults.has(fault)) in.faults.emplace_back(safety::to_string(fault));
  }
  in.feedback_complete = outputs.feedback_complete;
  in.clamp_events = clamp_events_;
  in.command_age_s =
      outputs.command_age_ns < 0 ? -1.0 : static_cast<double>(outputs.command_age_ns) / 1e9;
  in.command_timeout_s = static_cast<double>(limits.command_timeout_ns) / 1e9;
  in.sensors = std::move(sensors);
  in.now_mono_ns = now_ns;
  return in;
}

std::string StatusReport::line(const safety::State& state, const safety::Outputs& outputs,
                               const LoopStats& loop, const can::CanCounters& bus,
                               std::uint64_t tx_failures, bool recording) const {
  const auto& r = state.report;
  const auto& c = state.counters;
  return fmt::format(
      "mode={} speed_mps={:.2f} steer_rad={:.3f} gear={} enable={} cmd_age_ms={} faults={} "
      "cmds={} rejected={} clamps={} timeouts={} overrides={} ticks={} overruns={} max_work_us={} "
      "late_p50_us={} late_p99_us={} late_max_us={} rx={} tx={} tx_failed={} recording={} "
      "rx_error_frames={}",
      safety::to_string(state.mode), r ? r->speed_mps : 0.0, r ? r->steer_angle_rad : 0.0,
      vehicle::to_string(r ? r->gear : safety::Gear::kNone), outputs.actuation.enable,
      outputs.command_age_ns < 0 ? -1 : outputs.command_age_ns / 1'000'000,
      fault_names(state.latched), c.commands_accepted, c.commands_rejected, clamp_events_,
      c.command_timeouts, c.overrides, loop.ticks, loop.overruns, loop.max_work_ns / 1000,
      loop.lateness.quantile_ns(0.5) / 1000, loop.lateness.quantile_ns(0.99) / 1000,
      loop.lateness.max_ns() / 1000, bus.rx_frames, bus.tx_frames, tx_failures, recording,
      bus.rx_error_frames);
}

}  // namespace zeus::daemon
