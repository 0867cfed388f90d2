// Encode and decode message payloads with a Message's precomputed plan.
// Raw values are exact 64-bit integers (never via double); physical = raw * factor + offset.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <variant>
#include <vector>

#include "zeus/dbc/can_frame.hpp"
#include "zeus/dbc/model.hpp"
#include "zeus/dbc/result.hpp"

namespace zeus::dbc {

struct DecodedSignal {
  // Sign-extended for signed signals, zero-extended for unsigned, IEEE bits for float signals.
  std::uint64_t raw_bits = 0;
  double physical = 0.0;
  // False when the active multiplexor value does not select the signal, or the payload is too
  // short to hold it; raw_bits and physical are then 0.
  bool present = false;

  std::int64_t raw_signed() const { return static_cast<std::int64_t>(raw_bits); }
  std::uint64_t raw_unsigned() const { return raw_bits; }
};

// Hot path: writes out[i] for message.signals[i] (out.size() must be >= signals.size()).
// Allocates nothing. Returns the number of present signals.
std::size_t decode(const Message& message, std::span<const std::uint8_t> payload,
                   std::span<DecodedSignal> out) noexcept;

// Convenience: allocates the output vector.
std::vector<DecodedSignal> decode(const Message& message, std::span<const std::uint8_t> payload);

// One signal, ignoring multiplexing: its raw bits (extended as in DecodedSignal::raw_bits).
std::uint64_t extract_raw(const Message& message, std::size_t signal_index,
                          std::span<const std::uint8_t> payload) noexcept;
double raw_to_physical(const Signal& signal, std::uint64_t raw_bits) noexcept;

// Writes raw bits of one signal into the payload (other bits untouched). The payload must be
// at least plan().signals[i].needed_bytes long; the value is truncated to the signal length.
void insert_raw(const Message& message, std::size_t signal_index, std::uint64_t raw_bits,
                std::span<std::uint8_t> payload) noexcept;

// Physical value -> raw bits: rounds to the nearest raw step, checks the raw fits the signal
// and, when `check_range` and the signal has a [min|max], that the value is inside it. Errors
// name the signal, the value and the range.
Result<std::uint64_t> physical_to_raw(const Signal& signal, double physical,
                                      bool check_range = true);

// An exact raw integer, for 64-bit values a double cannot hold.
struct RawValue {
  std::uint64_t bits = 0;
};

struct SignalAssignment {
  std::string_view signal;
  std::variant<double, std::string_view, RawValue> value;  // physical, choice label, or raw
};

struct EncodeOptions {
  bool check_range = true;  // physical range [min|max] of each assigned signal
  // Strict: every present signal must be assigned (counter/checksum signals configured on the
  // message excepted), and an assigned signal must be selected by the multiplexor values.
  // Non-strict: unassigned signals take GenSigStartValue (or raw 0).
  bool strict = false;
  bool padding_ones = false;  // bits no present signal covers are 1 (else 0)
  // Fill the configured counter (with `counter`) and checksum after encoding.
  bool apply_integrity = true;
  std::uint64_t counter = 0;
};

// Encodes into payload (length must be message.length). Errors name the signal and value.
Result<void> encode(const Message& message, std::span<const SignalAssignment> assignments,
                    std::span<std::uint8_t> payload, const EncodeOptions& options = {});

// Encodes a whole frame (id, extended, fd, len from the message).
Result<CanFrame> encode_frame(const Message& message, std::span<const SignalAssignment> assignments,
                              const EncodeOptions& options = {});

}  // namespace zeus::dbc
