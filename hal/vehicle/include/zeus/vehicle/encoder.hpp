// The profile's side of the safety core's encoder seam: Actuation -> command frames, each
// message at its cycle time, with rolling counters and checksums.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/dbc/result.hpp"
#include "zeus/safety/actuation.hpp"
#include "zeus/safety/frame_check.hpp"
#include "zeus/vehicle/profile.hpp"

namespace zeus::vehicle {

// Every command quantity for one step, derived from an Actuation by the safety core's own
// definition (safety::tx_expected), so the frames and the core's TX decode check agree.
using CommandValues = std::array<double, kCommandQuantityCount>;
CommandValues command_values(const Profile& profile, const safety::Actuation& actuation);

// The safety core's name for what a command quantity carries (the *_active flags are enables).
safety::TxQuantity tx_quantity(CommandQuantity quantity);

class ProfileEncoder final : public safety::CommandEncoder {
 public:
  // The profile must outlive the encoder. Fails when a message cycle is not a whole multiple
  // of the control period.
  static dbc::Result<ProfileEncoder> create(const Profile& profile,
                                            safety::TimeNs control_period_ns);

  // Sends each command message whose cycle divides this step. Counters derive from
  // tick.cycle, so the frames depend only on (actuation, tick): a pure mapping (the torque of
  // torque-steered profiles is the core's, in Actuation::steer_torque).
  void encode(const safety::Actuation& actuation, const safety::TxTick& tick,
              safety::FrameSink& sink) const override;

  // Encodes one command message now (counter given), whatever its cycle. For tools and tests.
  dbc::CanFrame encode_message(std::size_t command_index, const CommandValues& values,
                               std::uint64_t counter) const;

  const Profile& profile() const { return *profile_; }
  // Steps between two frames of command message i.
  std::uint64_t divider(std::size_t command_index) const { return dividers_[command_index]; }

 private:
  ProfileEncoder(const Profile& profile, std::vector<std::uint64_t> dividers);

  const Profile* profile_;
  std::vector<std::uint64_t> dividers_;
  std::vector<dbc::CanFrame> templates_;  // start values of every signal, per command message
};

}  // namespace zeus::vehicle
