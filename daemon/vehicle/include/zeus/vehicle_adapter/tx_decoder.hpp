// The profile's reading of its own command frames, for the safety core's TX decode check: the
// same field specs the encoder writes with, run in reverse over the DBC codec, so every frame
// that leaves step() is compared with the actuation it was meant to carry.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/safety/frame_check.hpp"
#include "zeus/vehicle/message_index.hpp"
#include "zeus/vehicle/profile.hpp"

namespace zeus::vehicle_adapter {

class ProfileCommandDecoder final : public safety::CommandDecoder {
 public:
  // The profile must outlive the decoder.
  explicit ProfileCommandDecoder(const vehicle::Profile& profile);

  // A frame of one of the profile's command messages with its full length: every mapped
  // quantity with its tolerance; `intact` is false when the checksum fails or a constant
  // field does not hold its value. Anything else: nullopt.
  std::optional<safety::DecodedCommand> decode(const dbc::CanFrame& frame) const override;

  // The tolerance of field f of command message i (half a raw step, in quantity units).
  double tolerance(std::size_t message, std::size_t field) const;

 private:
  struct Field {
    safety::TxQuantity quantity = safety::TxQuantity::kEnable;
    double tolerance = 0.0;
    std::optional<std::uint64_t> constant_raw;  // constant fields: the raw bits they must hold
  };

  const vehicle::Profile* profile_;
  vehicle::MessageIndex index_;
  std::vector<std::vector<Field>> fields_;  // per command message, per field spec
};

}  // namespace zeus::vehicle_adapter
