// Internal: byte-order loads/stores and the plan-driven field extract/insert shared by the
// codec and the checksum code.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>

#include "zeus/dbc/decode_plan.hpp"

namespace zeus::dbc::detail {

// Payload copy padded so an 8-byte window plus a spill byte never reads past the end.
inline constexpr std::size_t kPaddedBytes = 64 + 16;

inline std::uint64_t load_le64(const std::uint8_t* p) noexcept {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof v);
  if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap64(v);
  return v;
}

inline std::uint64_t load_be64(const std::uint8_t* p) noexcept {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof v);
  if constexpr (std::endian::native == std::endian::little) v = __builtin_bswap64(v);
  return v;
}

inline void store_le64(std::uint8_t* p, std::uint64_t v) noexcept {
  if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap64(v);
  std::memcpy(p, &v, sizeof v);
}

inline void store_be64(std::uint8_t* p, std::uint64_t v) noexcept {
  if constexpr (std::endian::native == std::endian::little) v = __builtin_bswap64(v);
  std::memcpy(p, &v, sizeof v);
}

// Field bits (zero-extended) from a padded buffer.
inline std::uint64_t extract_field(const SignalPlan& p, const std::uint8_t* buf) noexcept {
  const std::uint8_t* at = buf + p.byte_offset;
  if (!p.spills) [[likely]] {
    // One load, an optional byte swap (a select, not a branch) and a shift.
    std::uint64_t w;
    std::memcpy(&w, at, sizeof w);
    const std::uint64_t swapped = __builtin_bswap64(w);
    const bool want_swapped = p.big_endian == (std::endian::native == std::endian::little);
    w = want_swapped ? swapped : w;
    return (w >> p.right_shift) & p.mask;
  }
  if (!p.big_endian) {
    std::uint64_t w = load_le64(at) >> p.bit_shift;
    if (p.spills) w |= static_cast<std::uint64_t>(at[8]) << (64 - p.bit_shift);
    return w & p.mask;
  }
  std::uint64_t w = load_be64(at);
  if (!p.spills) return (w >> (64 - p.bit_shift - p.length)) & p.mask;
  w = (w << p.bit_shift) | (static_cast<std::uint64_t>(at[8]) >> (8 - p.bit_shift));
  return w >> (64 - p.length);
}

// Writes field bits into a padded buffer, leaving every other bit as it was.
inline void insert_field(const SignalPlan& p, std::uint8_t* buf, std::uint64_t raw) noexcept {
  std::uint8_t* at = buf + p.byte_offset;
  raw &= p.mask;
  if (!p.big_endian) {
    std::uint64_t w = load_le64(at);
    w = (w & ~(p.mask << p.bit_shift)) | (raw << p.bit_shift);
    store_le64(at, w);
    if (p.spills) {
      const unsigned high_shift = 64U - p.bit_shift;
      const auto high_mask = static_cast<std::uint8_t>(p.mask >> high_shift);
      const auto high = static_cast<std::uint8_t>(raw >> high_shift);
      at[8] = static_cast<std::uint8_t>((at[8] & ~high_mask) | high);
    }
    return;
  }
  std::uint64_t w = load_be64(at);
  if (!p.spills) {
    const unsigned pos = 64U - p.bit_shift - p.length;
    w = (w & ~(p.mask << pos)) | (raw << pos);
    store_be64(at, w);
    return;
  }
  const unsigned low_count = p.bit_shift + p.length - 64U;  // bits that go into byte 8
  const std::uint64_t word_mask = p.mask >> low_count;
  w = (w & ~word_mask) | (raw >> low_count);
  store_be64(at, w);
  const auto low_mask = static_cast<std::uint8_t>(((1U << low_count) - 1U) << (8U - low_count));
  const auto low = static_cast<std::uint8_t>((raw & ((1U << low_count) - 1U)) << (8U - low_count));
  at[8] = static_cast<std::uint8_t>((at[8] & ~low_mask) | low);
}

inline void copy_padded(std::span<const std::uint8_t> payload, std::uint8_t* buf,
                        std::uint8_t fill = 0) noexcept {
  std::memset(buf, fill, kPaddedBytes);
  const std::size_t n = payload.size() < 64 ? payload.size() : 64;
  if (n != 0) std::memcpy(buf, payload.data(), n);
}

}  // namespace zeus::dbc::detail
