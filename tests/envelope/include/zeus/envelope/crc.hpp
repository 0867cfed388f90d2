// CRC-8 SAE J1850 (poly 0x1D, init 0xFF, no reflection, xor-out 0xFF; the catalogue's
// CRC-8/SAE-J1850, check value 0x4B over "123456789"), bit by bit as the standard states it.
#pragma once

#include <cstdint>
#include <span>

namespace zeus::envelope {

std::uint8_t crc8_sae_j1850(std::span<const std::uint8_t> bytes);

}  // namespace zeus::envelope
