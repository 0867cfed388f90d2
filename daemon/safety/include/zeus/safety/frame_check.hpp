// The TX decode check: every frame an encoder emits is read back by the profile's own decoder
// and must say what the step's actuation says (opendbc's safety modes check the frame's bytes,
// not the intent). This header holds the seam the profile implements and the one definition
// of what each command quantity must be for an actuation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/safety/actuation.hpp"
#include "zeus/safety/fixed_vector.hpp"
#include "zeus/safety/limits.hpp"

namespace zeus::safety {

// A command quantity a frame can carry, in the core's terms.
enum class TxQuantity : std::uint8_t {
  kEnable,          // any enable / active flag: 1 while actuating
  kSteerAngle,      // rad, Actuation::steer_angle_rad
  kSteerTorque,     // raw actuator units, Actuation::steer_torque
  kAccel,           // m/s², the signed total target
  kPropulsion,      // m/s², the powertrain's share: max(accel, Limits::propulsion_min_mps2)
  kBrakeDecel,      // m/s² >= 0, the friction brake's share
  kBrakeHold,       // 1 while holding at standstill
  kBrakeState,      // 0 released, 1 braking, 2 holding
  kGear,            // the Gear's number
  kSteerRateLimit,  // rad/s, the fastest rate of Limits::steer_rate_table (the ECU's guard)
};
constexpr int kTxQuantityCount = 10;
constexpr std::size_t kMaxTxValues = 16;  // quantities one frame may carry

// One quantity as the frame says it, and how far a correct encoder may be off (the signal's
// rounding: half a raw step in quantity units; 0 for flags and enumerations).
struct TxValue {
  TxQuantity quantity = TxQuantity::kEnable;
  double value = 0.0;
  double tolerance = 0.0;
};

struct DecodedCommand {
  FixedVector<TxValue, kMaxTxValues> values;
  bool intact = true;  // checksum verifies and every constant field holds its value
};

// Implemented by daemon/vehicle for each profile from the same field specs: pure, no I/O, no
// allocation. nullopt = not a frame of the profile's command messages (a mismatch).
class CommandDecoder {
 public:
  virtual std::optional<DecodedCommand> decode(const dbc::CanFrame& frame) const = 0;

 protected:
  ~CommandDecoder() = default;
};

// What `actuation` implies for `quantity` (NaN for an unknown quantity). Encoders derive their
// signal values from this, so the split into propulsion and friction brake is defined once.
double tx_expected(TxQuantity quantity, const Actuation& actuation, const Limits& limits);

// Whether a decoded frame says what `actuation` says: intact, and every carried quantity
// within its tolerance of tx_expected().
bool matches(const DecodedCommand& decoded, const Actuation& actuation, const Limits& limits);

}  // namespace zeus::safety
