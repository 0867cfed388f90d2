// The one CAN frame value type shared by the DBC codec, the CAN HAL, the safety core and tools.
// Plain data, no kernel headers: it converts to/from struct canfd_frame in hal/can.
#pragma once

#include <array>
#include <cstdint>
#include <span>

namespace zeus::dbc {

struct CanFrame {
  static constexpr std::uint32_t kMaxStandardId = 0x7FF;
  static constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;
  static constexpr std::size_t kMaxClassicLen = 8;
  static constexpr std::size_t kMaxFdLen = 64;

  std::uint32_t id = 0;   // 11- or 29-bit identifier, without flag bits
  bool extended = false;  // 29-bit identifier
  bool fd = false;        // CAN FD frame (len may be up to 64)
  bool brs = false;       // CAN FD bit-rate switch
  bool esi = false;       // CAN FD error state indicator
  bool remote = false;    // remote transmission request (classic CAN only)
  bool error = false;     // error frame (id holds CAN_ERR_* class bits)
  std::uint8_t len = 0;   // payload length in bytes (DLC already decoded)
  std::array<std::uint8_t, kMaxFdLen> data{};
  std::int64_t stamp_ns = 0;  // receive time (kernel or bus timestamp); 0 when unknown

  std::span<const std::uint8_t> payload() const { return {data.data(), len}; }
  std::span<std::uint8_t> payload() { return {data.data(), len}; }

  friend bool operator==(const CanFrame& a, const CanFrame& b) {
    if (a.id != b.id || a.extended != b.extended || a.fd != b.fd || a.brs != b.brs ||
        a.esi != b.esi || a.remote != b.remote || a.error != b.error || a.len != b.len) {
      return false;
    }
    for (std::size_t i = 0; i < a.len; ++i) {
      if (a.data[i] != b.data[i]) return false;
    }
    return true;  // stamp_ns is metadata, not identity
  }
};

// Valid CAN FD payload lengths; a classic frame may have any length 0..8.
constexpr bool is_valid_fd_len(std::size_t len) {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 ||
         len == 64;
}

}  // namespace zeus::dbc
