// Precomputed per-message decode plan: everything the hot decode loop needs, flattened so that
// decoding a signal is one unaligned 8-byte load, a shift, a mask and a multiply-add.
// Built by Database::finalize(); read by codec.hpp. Not meant to be filled by hand.
#pragma once

#include <cstdint>
#include <vector>

namespace zeus::dbc {

struct ChecksumScheme;

enum class PlanKind : std::uint8_t { kUnsigned, kSigned, kFloat32, kFloat64 };

struct SignalPlan {
  std::uint64_t mask = 0;      // low `length` bits
  std::uint64_t sign_bit = 0;  // 1 << (length-1) for signed integers, else 0 (branch-free extend)
  double factor = 1.0;
  double offset = 0.0;
  std::uint16_t byte_offset = 0;   // first byte of the 8-byte window
  std::uint16_t needed_bytes = 0;  // payload bytes the signal needs (0xFFFF: can never fit)
  std::uint8_t bit_shift = 0;      // LE: right shift of the LE word; BE: bit index of the MSB
  std::uint8_t length = 0;
  bool big_endian = false;
  bool spills = false;  // the field straddles 9 bytes (only possible when length > 56)
  // Right shift of the 8-byte window (read in the signal's byte order) for non-spilling fields.
  std::uint8_t right_shift = 0;
  // Raw converts to double as int64 (signed, or unsigned shorter than 64 bits): the hot case.
  bool plain_integer = true;
  PlanKind kind = PlanKind::kUnsigned;
  std::int32_t mux_parent = -1;       // index of the multiplexor signal, -1 when always present
  std::uint32_t mux_range_begin = 0;  // [begin, end) into MessagePlan::mux_ranges
  std::uint32_t mux_range_end = 0;
  friend bool operator==(const SignalPlan&, const SignalPlan&) = default;
};

struct MuxRangePlan {
  std::uint64_t low = 0;
  std::uint64_t high = 0;
  friend bool operator==(const MuxRangePlan&, const MuxRangePlan&) = default;
};

struct IntegrityPlan {
  const ChecksumScheme* scheme = nullptr;  // nullptr: no checksum
  std::int32_t checksum_signal = -1;
  std::int32_t counter_signal = -1;
  std::uint64_t counter_modulus = 0;
  friend bool operator==(const IntegrityPlan&, const IntegrityPlan&) = default;
};

struct MessagePlan {
  std::vector<SignalPlan> signals;   // same order as Message::signals
  std::vector<std::uint32_t> order;  // decode order: multiplexors before their dependants
  std::vector<MuxRangePlan> mux_ranges;
  bool multiplexed = false;
  // Bytes of zero-padded buffer the decode windows touch (<= 80); classic frames need <= 24.
  std::uint16_t window_bytes = 0;
  IntegrityPlan integrity;
  friend bool operator==(const MessagePlan&, const MessagePlan&) = default;
};

}  // namespace zeus::dbc
