#include "zeus/envelope/crc.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string_view>

namespace zeus::envelope {
namespace {

std::span<const std::uint8_t> bytes(std::string_view text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

TEST(Crc8SaeJ1850, PublishedCheckValue) {
  // The CRC catalogue's CRC-8/SAE-J1850: check = 0x4B over "123456789".
  EXPECT_EQ(crc8_sae_j1850(bytes("123456789")), 0x4B);
}

TEST(Crc8SaeJ1850, EmptyInputIsInitXorOut) {
  EXPECT_EQ(crc8_sae_j1850({}), 0x00);
}

TEST(Crc8SaeJ1850, AgreesWithTheDocumentedZeusDbwFrame) {
  // docs/dbc.md: DBW_EnableCmd EnableRequest=1 counter 3 encodes as 060#0100000000000370.
  const std::array<std::uint8_t, 7> covered{0x01, 0, 0, 0, 0, 0, 0x03};
  EXPECT_EQ(crc8_sae_j1850(covered), 0x70);
}

TEST(Crc8SaeJ1850, EverySingleBitFlipChangesIt) {
  std::array<std::uint8_t, 7> data{0x12, 0x34, 0x56, 0x78, 0x9A, 0xBC, 0xDE};
  const auto good = crc8_sae_j1850(data);
  for (std::size_t i = 0; i < data.size() * 8; ++i) {
    data[i / 8] ^= static_cast<std::uint8_t>(1U << (i % 8));
    EXPECT_NE(crc8_sae_j1850(data), good) << "bit " << i;
    data[i / 8] ^= static_cast<std::uint8_t>(1U << (i % 8));
  }
}

}  // namespace
}  // namespace zeus::envelope
