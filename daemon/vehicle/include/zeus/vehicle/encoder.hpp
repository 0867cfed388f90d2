// The profile's side of the safety core's encoder seam: Actuation -> command frames, each
// message at its cycle time, with rolling counters and checksums.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/dbc/result.hpp"
#include "zeus/safety/actuation.hpp"
#include "zeus/safety/feedback.hpp"
#include "zeus/vehicle/profile.hpp"

namespace zeus::vehicle {

// Every command quantity for one step, derived from an Actuation (see CommandQuantity).
using CommandValues = std::array<double, kCommandQuantityCount>;
CommandValues command_values(const Profile& profile, const safety::Actuation& actuation,
                             double steer_torque);

// State of the steer_torque_from_angle hook (the only stateful part of an encoder).
struct SteerTorqueState {
  double last_torque = 0.0;
  std::uint64_t last_cycle = 0;
  bool started = false;
};
// One evaluation of the hook: the torque to command this frame.
double steer_torque(const SteerTorqueHook& hook, const safety::Actuation& actuation,
                    const safety::VehicleReport& measured, SteerTorqueState& state);

class ProfileEncoder final : public safety::CommandEncoder {
 public:
  // The profile must outlive the encoder. Fails when a message cycle is not a whole multiple
  // of the control period.
  static dbc::Result<ProfileEncoder> create(const Profile& profile,
                                            safety::TimeNs control_period_ns);

  // Sends each command message whose cycle divides this step. Counters derive from
  // tick.cycle, so the frames depend only on (actuation, tick) -- plus, for torque-steered
  // profiles, the measured state given to observe() and the hook's torque history.
  void encode(const safety::Actuation& actuation, const safety::TxTick& tick,
              safety::FrameSink& sink) const override;

  // Latest decoded feedback, for hooks that close a loop on the measured state.
  void observe(const safety::VehicleReport& report) { measured_ = report; }

  // Encodes one command message now (counter given), whatever its cycle. For tools and tests.
  dbc::CanFrame encode_message(std::size_t command_index, const CommandValues& values,
                               std::uint64_t counter) const;

  // Values clamped to what a signal can carry (DBC range or bit width): should stay 0 when the
  // safety core's limits sit inside the DBC ranges.
  std::uint64_t saturations() const { return saturations_; }
  const Profile& profile() const { return *profile_; }
  // Steps between two frames of command message i.
  std::uint64_t divider(std::size_t command_index) const { return dividers_[command_index]; }

 private:
  ProfileEncoder(const Profile& profile, std::vector<std::uint64_t> dividers);

  const Profile* profile_;
  std::vector<std::uint64_t> dividers_;
  std::vector<dbc::CanFrame> templates_;  // start values of every signal, per command message
  std::vector<bool> carries_torque_;      // per command message: maps steer_torque
  safety::VehicleReport measured_{};
  mutable SteerTorqueState torque_state_{};
  mutable std::uint64_t saturations_ = 0;
};

}  // namespace zeus::vehicle
