// Faults, clamp events and counters: everything the status topic and the logs report.
#pragma once

#include <cstdint>

#include "zeus/safety/types.hpp"

namespace zeus::safety {

// Conditions that latch FAULT (bits of FaultSet).
enum class Fault : std::uint8_t {
  kRxCounter,          // rolling counter skipped or repeated
  kRxChecksum,         // checksum wrong
  kRxLag,              // a feedback message older than feedback_lag_periods periods
  kRxUnknown,          // an RxEvent names a message not in Config::rx
  kEcuFault,           // the by-wire ECU reports a fault
  kTxNotWhitelisted,   // the encoder produced a frame not on the TX whitelist
  kTxOverflow,         // the encoder produced more frames than a step may send
  kClockBackwards,     // `now` earlier than the previous step
  kEstop,              // operator e-stop while not actuating
  kForeignSender,      // a frame with one of our own TX ids was received: someone else sends it
  kBusError,           // the CAN controller is error-passive or bus-off
  kEcuEnableMismatch,  // the ECU's reported enable state disagrees with ours beyond the grace
  kSpeedMismatch,      // the speed sources (vehicle, wheels) disagree beyond the tolerance
  kTxRate,             // a command frame would leave sooner than its message's minimum interval
  kTxMismatch,         // an outgoing frame, decoded by the profile, differs from the actuation
};
constexpr int kFaultCount = 15;

class FaultSet {
 public:
  void set(Fault f) { bits_ |= bit(f); }
  bool has(Fault f) const { return (bits_ & bit(f)) != 0; }
  bool any() const { return bits_ != 0; }
  void clear() { bits_ = 0; }
  std::uint32_t bits() const { return bits_; }
  void merge(FaultSet other) { bits_ |= other.bits_; }
  friend bool operator==(FaultSet, FaultSet) = default;

 private:
  static constexpr std::uint32_t bit(Fault f) { return 1u << static_cast<unsigned>(f); }
  std::uint32_t bits_ = 0;
};

// Which bound clamped a value.
enum class Bound : std::uint8_t {
  kSteerAngle,
  kLatAccel,
  kSteerRate,
  kLatJerk,
  kAccelMax,
  kAccelMin,
  kSpeedCap,  // accel capped because speed is at/above the (possibly health-reduced) cap
  kJerkUp,
  kJerkDown,
  kBrakeMax,
  kBrakeMin,  // negative brake demand
  kBrakeRate,
  kGearNotAllowed,  // gear request refused: not at standstill with the brake held
};
constexpr int kBoundCount = 13;

struct ClampEvent {
  Bound bound = Bound::kSteerAngle;
  double requested = 0.0;  // value before this bound
  double applied = 0.0;    // value after it (for kGearNotAllowed: gear numbers)
};

struct Counters {
  std::uint64_t steps = 0;
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_rejected = 0;  // NaN/inf/garbage/out of order
  std::uint64_t clamps = 0;
  std::uint64_t command_timeouts = 0;
  std::uint64_t overrides = 0;
  std::uint64_t requests_refused = 0;
  std::uint64_t rx_counter_errors = 0;
  std::uint64_t rx_checksum_errors = 0;
  std::uint64_t rx_lag_errors = 0;
  std::uint64_t rx_unknown = 0;
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_dropped = 0;
  std::uint64_t deadline_overruns = 0;
  std::uint64_t safe_stops = 0;
  std::uint64_t faults = 0;
  std::uint64_t foreign_frames = 0;  // frames with our own TX ids sent by someone else
};

const char* to_string(Fault fault);
const char* to_string(Bound bound);

}  // namespace zeus::safety
