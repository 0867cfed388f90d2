// The profile's side of the safety core's encoder seam: Actuation -> command frames, each
// message at its cycle time, with rolling counters and checksums.
#pragma once

#include <cstdint>
#include <vector>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/dbc/result.hpp"
#include "zeus/safety/actuation.hpp"
#include "zeus/safety/frame_check.hpp"
#include "zeus/safety/limits.hpp"
#include "zeus/vehicle/frames.hpp"
#include "zeus/vehicle/quantity.hpp"
#include "zeus/vehicle_adapter/profile.hpp"

namespace zeus::vehicle_adapter {

// Every command quantity for one step, derived from an Actuation by the safety core's own
// definition (safety::tx_expected), so the frames and the core's TX decode check agree.
vehicle::CommandValues command_values(const safety::Limits& limits,
                                      const safety::Actuation& actuation);

// The safety core's name for what a command quantity carries (the *_active flags are enables).
safety::TxQuantity tx_quantity(vehicle::CommandQuantity quantity);

class ProfileEncoder final : public safety::CommandEncoder {
 public:
  // The profile must outlive the encoder. Fails when a message cycle is not a whole multiple
  // of the control period.
  static dbc::Result<ProfileEncoder> create(const SafetyProfile& profile,
                                            safety::TimeNs control_period_ns);

  // Sends each command message whose cycle divides this step. Counters derive from
  // tick.cycle, so the frames depend only on (actuation, tick): a pure mapping (the torque of
  // torque-steered profiles is the core's, in Actuation::steer_torque).
  void encode(const safety::Actuation& actuation, const safety::TxTick& tick,
              safety::FrameSink& sink) const override;

  // Encodes one command message now (counter given), whatever its cycle. For tools and tests.
  dbc::CanFrame encode_message(std::size_t command_index, const vehicle::CommandValues& values,
                               std::uint64_t counter) const {
    return frames_.encode(command_index, values, counter);
  }

  const SafetyProfile& profile() const { return *profile_; }
  // Steps between two frames of command message i.
  std::uint64_t divider(std::size_t command_index) const { return dividers_[command_index]; }

 private:
  ProfileEncoder(const SafetyProfile& profile, std::vector<std::uint64_t> dividers);

  const SafetyProfile* profile_;
  std::vector<std::uint64_t> dividers_;
  vehicle::CommandFrameEncoder frames_;
};

}  // namespace zeus::vehicle_adapter
