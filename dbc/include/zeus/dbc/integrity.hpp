// Rolling counters and checksums as message-level hooks configured by data
// (Message::integrity, from DBC attributes or Database::configure_integrity).
//
// Built-in checksum schemes (formulas in docs/dbc.md):
//   xor8                 XOR of every payload byte, checksum field cleared, checksum-only bytes
//                        skipped
//   crc8_j1850           CRC-8 SAE J1850 (poly 0x1D, init 0xFF, xor-out 0xFF), same coverage
//   gm_lkas_steer_12bit  GM Global-A ASCMLKASteeringCmd: (0x1000 - word12 - counter) & 0xFFF,
//                        word12 = ((b0 & 0x0F) << 8) | b1 (active bit + 11-bit command)
//   gm_gas_regen         GM ASCMGasRegenCmd 25-bit: (~b1 << 16) | (~b2 << 8) | (-b3 - counter)
//   gm_friction_brake    GM EBCMFrictionBrakeCmd: (0x10000 - ((b0 << 8) | b1) - counter) & 0xFFFF
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/dbc/model.hpp"
#include "zeus/dbc/result.hpp"

namespace zeus::dbc {

struct ChecksumInput {
  const Message& message;
  std::span<const std::uint8_t> payload;  // the frame payload with the checksum field cleared
  std::uint64_t counter = 0;              // rolling counter value (0 when none configured)
  const Signal& checksum_signal;
};

// Returns the checksum value (raw, not yet truncated to the checksum signal length).
using ChecksumFunction = std::uint64_t (*)(const ChecksumInput& input);

struct ChecksumScheme {
  std::string name;
  ChecksumFunction compute = nullptr;
  std::uint32_t min_bits = 1;  // the checksum signal must be at least this long
};

// Named schemes. The built-ins are always there; a profile may add its own before binding.
class ChecksumRegistry {
 public:
  static ChecksumRegistry& instance();
  const ChecksumScheme* find(std::string_view name) const;
  // False when the name is taken (built-ins cannot be replaced).
  bool add(std::string name, ChecksumFunction compute, std::uint32_t min_bits = 1);
  std::vector<std::string> names() const;

 private:
  ChecksumRegistry();
  std::vector<ChecksumScheme> schemes_;  // reserved up front: pointers into it stay valid
};

// The built-in checksum algorithms, callable directly (tests and ad-hoc tools).
std::uint8_t xor8(std::span<const std::uint8_t> bytes) noexcept;
std::uint8_t crc8_j1850(std::span<const std::uint8_t> bytes) noexcept;

bool has_checksum(const Message& message);
bool has_counter(const Message& message);

// Checksum of the payload as the configured scheme computes it; nullopt without a checksum.
std::optional<std::uint64_t> compute_checksum(const Message& message,
                                              std::span<const std::uint8_t> payload);
// Writes the checksum into the frame. Error when the message has none configured or the frame
// is shorter than the message.
Result<void> apply_checksum(const Message& message, CanFrame& frame);
Result<void> apply_checksum(const Message& message, std::span<std::uint8_t> payload);
// False on mismatch, short frame, or no checksum configured.
bool verify_checksum(const Message& message, const CanFrame& frame);
bool verify_checksum(const Message& message, std::span<const std::uint8_t> payload);

// The rolling counter value in the frame; nullopt without a counter or for a short frame.
std::optional<std::uint64_t> counter_value(const Message& message, const CanFrame& frame);
std::optional<std::uint64_t> counter_value(const Message& message,
                                           std::span<const std::uint8_t> payload);
// Sets the counter (value taken modulo the counter modulus).
Result<void> set_counter(const Message& message, CanFrame& frame, std::uint64_t counter);
// (counter + 1) modulo the counter modulus; 0 without a counter.
std::uint64_t next_counter(const Message& message, std::uint64_t counter);
// True when `current` is the value after `previous` (a receiver's rolling-counter check).
bool counter_follows(const Message& message, std::uint64_t previous, std::uint64_t current);

// Sets the counter, then the checksum: the one call a sender needs per cycle.
Result<void> apply_integrity(const Message& message, CanFrame& frame, std::uint64_t counter);

}  // namespace zeus::dbc
