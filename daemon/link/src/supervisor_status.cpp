#include "supervisor_status.hpp"

#include <algorithm>
#include <type_traits>
#include <vector>

#include "zeus/hal/clock.hpp"
#include "zeus/interface/text.hpp"
#include "zeus/interface/time.hpp"
#include "zeus/link/wire_codes.hpp"

namespace zeus::link {

namespace itf = zeus::interface;

namespace {
// The status's sequence bounds (zeus_msgs.idl).
constexpr std::size_t kMaxStatusFaults = 32;
constexpr std::size_t kMaxStatusSensors = 32;
}  // namespace

void write_supervisor_status(const itf::Writer<itf::SupervisorStatus>& writer,
                             const std::string& self_id, safety::Mode mode, const StatusInputs& in,
                             const LinkStatusView& link, const AdapterConfig& vehicle) {
  itf::SupervisorStatus s{};
  s.commands_accepted = link.counters.accepted;
  s.rejected_not_commander = link.counters.not_commander;
  s.rejected_stale = link.counters.stale;
  s.rejected_replayed = link.counters.replayed;
  s.rejected_future = link.counters.future;
  s.rejected_invalid = link.counters.invalid;
  s.liveliness_lost = link.liveliness_lost;
  s.deadline_missed = link.deadline_missed;
  s.header.stamp = itf::to_time(hal::realtime_ns());
  itf::set_text(s.header.frame_id, self_id);
  s.mode = to_wire(mode);
  s.feedback_complete = in.feedback_complete;
  itf::set_text(s.commander_id, link.commander_id);
  itf::set_text(s.commander_name, link.commander_name);
  itf::set_text(s.last_rejection, link.last_rejection);
  s.clamp_events = in.clamp_events;
  s.command_age_s = in.command_age_s;
  s.command_timeout_s = in.command_timeout_s;
  itf::set_text(s.vehicle_profile, vehicle.vehicle_profile);
  const Capabilities can = capabilities(vehicle);
  s.gear_by_wire = can.gear_by_wire;
  s.curvature_steering = can.curvature_steering;
  s.torque_longitudinal = can.torque_longitudinal;

  // The sequences are bounded too: a sample beyond a bound would not be written at all.
  using FaultName = std::remove_pointer_t<decltype(s.faults._buffer)>;
  std::vector<FaultName> faults(std::min(in.faults.size(), kMaxStatusFaults));
  for (std::size_t i = 0; i < faults.size(); ++i) itf::set_text(faults[i], in.faults[i]);
  itf::borrow(s.faults, faults.data(), faults.size());

  std::vector<itf::SensorStatus> sensors(std::min(in.sensors.size(), kMaxStatusSensors));
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const auto& h = in.sensors[i];
    itf::set_text(sensors[i].name, h.name);
    itf::set_text(sensors[i].status, std::string(hal::to_string(h.status)));
    sensors[i].expected_rate_hz = h.expected_rate_hz;
    sensors[i].measured_rate_hz = h.measured_rate_hz;
    sensors[i].age_s =
        h.last_sample_ns == 0 ? -1.0 : static_cast<double>(in.now_mono_ns - h.last_sample_ns) / 1e9;
    sensors[i].errors = h.errors;
    sensors[i].drops = h.drops;
  }
  itf::borrow(s.sensors, sensors.data(), sensors.size());
  writer.write(s);
}

}  // namespace zeus::link
