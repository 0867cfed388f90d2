#include "zeus/envelope/bits.hpp"

namespace zeus::envelope {
namespace {

// Payload bit positions of the field, most significant value bit first; false if any falls
// outside `size_bytes` (or the field is malformed).
template <typename Visit>
bool walk(const BitField& field, std::size_t size_bytes, Visit visit) {
  if (field.length < 1 || field.length > 64 || field.start < 0) return false;
  const auto bits = static_cast<long>(size_bytes * 8);
  if (field.intel) {
    for (int k = field.length - 1; k >= 0; --k) {
      const long position = static_cast<long>(field.start) + k;
      if (position >= bits) return false;
      visit(k, position);
    }
    return true;
  }
  long position = field.start;
  for (int k = field.length - 1; k >= 0; --k) {
    if (position < 0 || position >= bits) return false;
    visit(k, position);
    position = position % 8 == 0 ? position + 15 : position - 1;
  }
  return true;
}

}  // namespace

bool extract_bits(std::span<const std::uint8_t> payload, const BitField& field,
                  std::uint64_t& raw) {
  std::uint64_t value = 0;
  const bool fits = walk(field, payload.size(), [&](int k, long position) {
    const auto byte = payload[static_cast<std::size_t>(position / 8)];
    if (((byte >> (position % 8)) & 1U) != 0) value |= std::uint64_t{1} << k;
  });
  if (fits) raw = value;
  return fits;
}

std::int64_t to_signed(const BitField& field, std::uint64_t raw) {
  if (!field.is_signed || field.length >= 64) return static_cast<std::int64_t>(raw);
  const std::uint64_t sign = std::uint64_t{1} << (field.length - 1);
  if ((raw & sign) == 0) return static_cast<std::int64_t>(raw);
  return static_cast<std::int64_t>(raw) - static_cast<std::int64_t>(sign << 1);
}

bool insert_bits(std::span<std::uint8_t> payload, const BitField& field, std::uint64_t raw) {
  // Check first, so a field that does not fit leaves the payload untouched.
  if (!walk(field, payload.size(), [](int, long) {})) return false;
  walk(field, payload.size(), [&](int k, long position) {
    auto& byte = payload[static_cast<std::size_t>(position / 8)];
    const auto mask = static_cast<std::uint8_t>(1U << (position % 8));
    byte = static_cast<std::uint8_t>(((raw >> k) & 1U) != 0 ? (byte | mask) : (byte & ~mask));
  });
  return true;
}

std::uint64_t bytes_touched(const BitField& field) {
  std::uint64_t touched = 0;
  walk(field, 64, [&](int, long position) { touched |= std::uint64_t{1} << (position / 8); });
  return touched;
}

}  // namespace zeus::envelope
