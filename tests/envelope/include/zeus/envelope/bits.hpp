// Signal bits in a CAN payload, written from the DBC definition of start bit and byte order
// (Vector's "DBC file format" and cantools' convention), not from zeus_dbc:
//   Intel    (@1): `start` is the least significant bit; bit k of the value is payload bit
//                  start + k, payload bit b being bit (b % 8) of byte b / 8.
//   Motorola (@0): `start` is the most significant bit in the same numbering; walking to less
//                  significant bits goes down within a byte and then to bit 7 of the next byte.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace zeus::envelope {

struct BitField {
  int start = 0;
  int length = 1;  // 1..64
  bool intel = true;
  bool is_signed = false;
};

// The raw unsigned bits; false if the field does not fit in `payload`.
bool extract_bits(std::span<const std::uint8_t> payload, const BitField& field, std::uint64_t& raw);
// Two's complement when the field is signed.
std::int64_t to_signed(const BitField& field, std::uint64_t raw);
// Writes the low `length` bits of raw; false if the field does not fit.
bool insert_bits(std::span<std::uint8_t> payload, const BitField& field, std::uint64_t raw);
// Which payload bytes the field touches (bit i of the result = byte i), for up to 64 bytes.
std::uint64_t bytes_touched(const BitField& field);

}  // namespace zeus::envelope
