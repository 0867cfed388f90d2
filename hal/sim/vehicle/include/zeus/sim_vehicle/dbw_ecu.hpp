// The simulated by-wire ECU: what the car's ECU does with the profile's command frames (its
// own enable logic, command timeout, counter/checksum checks, driver override) and the report
// quantities it publishes. Pure: frames and time in, actuator requests and reports out.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/sim_vehicle/vehicle_model.hpp"
#include "zeus/vehicle/ecu.hpp"
#include "zeus/vehicle/profile.hpp"
#include "zeus/vehicle/quantity.hpp"

namespace zeus::sim_vehicle {

struct EcuParams {
  std::int64_t command_timeout_ns = 200'000'000;  // ECU drops enable after this silence
  double override_steer_torque_nm = 3.0;
  double override_pedal_pct = 5.0;
};

enum class EcuState : std::uint8_t { kStandby = 0, kEnabled = 1, kOverride = 2, kFault = 3 };
const char* to_string(EcuState state);

struct EcuStatus {
  EcuState state = EcuState::kStandby;
  bool enabled = false;
  bool override_steer = false, override_accel = false, override_brake = false;
  std::uint32_t faults = 0;  // bits (1 << vehicle::FaultKind)
  std::uint64_t commands_ok = 0;
  std::uint64_t commands_bad_counter = 0;
  std::uint64_t commands_bad_checksum = 0;
  std::uint64_t commands_bad_length = 0;
  std::uint64_t timeouts = 0;
  std::uint64_t disengagements = 0;
  std::string last_event;  // human readable, for the state output
};

class DbwEcu {
 public:
  DbwEcu(const vehicle::Profile& profile, EcuParams params);

  // One frame from the bus at time now_ns (every frame; non-command ones are ignored).
  void on_frame(const dbc::CanFrame& frame, std::int64_t now_ns);
  // Timeouts and overrides at now_ns; call once per simulation tick, before using request().
  void update(std::int64_t now_ns, const DriverInput& driver);

  // What the actuators are asked to do now (all released unless enabled).
  ActuatorRequest request() const;
  const EcuStatus& status() const { return status_; }
  // Report quantities for the measured vehicle state (pedals/torque from the driver).
  vehicle::ReportValues report_values(const VehicleState& vehicle, const DriverInput& driver,
                                      const VehicleParams& params) const;
  // Raises ECU fault bits on request (fault injection); cleared by clear_injected_faults().
  void inject_faults(std::uint32_t fault_bits) { injected_faults_ |= fault_bits; }
  void clear_injected_faults() { injected_faults_ = 0; }
  // An ECU that ignores the enable (fault injection): it drops out of enabled without raising
  // a fault and enables on no request until told otherwise.
  void ignore_enable(bool ignore) { ignoring_enable_ = ignore; }
  // What the fault fields of the reports show: detected plus injected.
  std::uint32_t reported_faults() const { return status_.faults | injected_faults_; }

 private:
  struct Track {
    std::int64_t last_ok_ns = 0;
    std::optional<std::uint64_t> last_counter;
  };
  void disengage(EcuState why, const std::string& event);
  // Message i's last valid frame is younger than the ECU's command timeout.
  bool fresh(std::size_t message, std::int64_t now_ns) const;
  // Some fresh command asks its actuator to be active (profiles without an enable message).
  bool actuator_requested(std::int64_t now_ns) const;

  const vehicle::Profile* profile_;
  EcuParams params_;
  vehicle::CommandFrameDecoder decoder_;
  std::optional<std::size_t> enable_message_;  // the message carrying `enable`, if any
  std::vector<Track> tracks_;
  // Per message, the quantities of its last valid frame (in sequence, checksum right): what the
  // ECU acts on. The decoder's own copy also holds frames the ECU rejected.
  std::vector<vehicle::CommandValues> accepted_;
  bool enable_requested_ = false;
  bool needs_release_ = false;  // after a disengagement: enable only after a 0 -> 1 edge
  std::int64_t now_ns_ = 0;
  std::uint32_t injected_faults_ = 0;
  bool ignoring_enable_ = false;
  EcuStatus status_;
};

}  // namespace zeus::sim_vehicle
