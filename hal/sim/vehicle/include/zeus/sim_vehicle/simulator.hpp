// The by-wire vehicle simulator without I/O: the ECU, the car, report scheduling and fault
// injection. The executable feeds it bus frames and wall-clock time; tests may drive it in
// lockstep. Control requests are JSON objects (one per line on the control channel).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "zeus/can/can_bus.hpp"
#include "zeus/dbc/can_frame.hpp"
#include "zeus/sim_vehicle/dbw_ecu.hpp"
#include "zeus/sim_vehicle/vehicle_model.hpp"
#include "zeus/vehicle/ecu.hpp"
#include "zeus/vehicle/profile.hpp"

namespace zeus::sim_vehicle {

struct SimOptions {
  VehicleParams vehicle;
  EcuParams ecu;
  Gear initial_gear = Gear::kPark;
  double initial_speed_mps = 0.0;
};

// Active fault injections (see docs/vehicle.md, "Fault injection").
struct Injection {
  DriverInput driver;
  std::int64_t driver_until_ns = -1;  // -1: until cleared
  bool silence_all = false;
  std::vector<bool> silenced;          // per report message
  std::int64_t silence_until_ns = -1;  // -1: until cleared
  std::vector<int> bad_counter;        // per report message: frames left with a stuck counter
  std::vector<int> bad_checksum;       // per report message: frames left with a wrong checksum
  int error_frames = 0;                // error frames still to emit
  can::BusState error_state = can::BusState::kErrorPassive;
  bool protocol_errors = false;  // the error frames report bit errors, no state change
};

class Simulator {
 public:
  Simulator(const vehicle::Profile& profile, SimOptions options, std::int64_t start_ns);

  void on_frame(const dbc::CanFrame& frame, std::int64_t now_ns);
  // Runs the ECU and the car up to now_ns and appends the report frames now due (and any
  // injected error frames) to `out`.
  void advance(std::int64_t now_ns, std::vector<dbc::CanFrame>& out);

  // One control request -> reply ({"ok": true, ...} or {"ok": false, "error": "..."}).
  nlohmann::json handle(const nlohmann::json& request, std::int64_t now_ns);
  nlohmann::json state_json() const;

  const VehicleState& vehicle() const { return model_.state(); }
  const DbwEcu& ecu() const { return ecu_; }
  std::int64_t now_ns() const { return now_ns_; }
  std::uint64_t frames_sent() const { return frames_sent_; }

 private:
  std::optional<std::size_t> report_index(const std::string& name) const;
  void expire_injections(std::int64_t now_ns);
  // Whether some report field shows this ECU fault kind, and the kinds that one does.
  bool carries_fault(vehicle::FaultKind kind) const;
  std::string carried_fault_kinds() const;

  const vehicle::Profile* profile_;
  VehicleModel model_;
  DbwEcu ecu_;
  vehicle::ReportFrameEncoder reports_;
  std::vector<std::int64_t> next_due_ns_;
  std::vector<std::uint64_t> counters_;
  Injection injection_;
  std::int64_t start_ns_;
  std::int64_t now_ns_;
  std::uint64_t frames_sent_ = 0;
  std::uint64_t frames_received_ = 0;
};

}  // namespace zeus::sim_vehicle
