// The checker's own bit extraction against values worked out by hand from the DBC rules
// (bits.hpp), for both byte orders, signed fields and fields that cross bytes.
#include "zeus/envelope/bits.hpp"

#include <gtest/gtest.h>

#include <array>

namespace zeus::envelope {
namespace {

std::uint64_t extract(const std::array<std::uint8_t, 8>& payload, BitField field) {
  std::uint64_t raw = 0;
  EXPECT_TRUE(extract_bits(payload, field, raw));
  return raw;
}

TEST(Bits, IntelLittleEndianSixteenBits) {
  // SteerAngleCmd : 0|16@1- ; 1000 = 0x03E8 is written low byte first.
  const std::array<std::uint8_t, 8> payload{0xE8, 0x03, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(extract(payload, {0, 16, true, true}), 0x03E8U);
}

TEST(Bits, IntelFieldCrossingThreeBytes) {
  // WheelSpeedFR : 13|13@1- ; raw 0x1ABC: bits 0-2 (100) in byte 1 bits 5-7 = 0x80, bits 3-10
  // (0x57) in byte 2, bits 11-12 (11) in byte 3 bits 0-1 = 0x03.
  const std::array<std::uint8_t, 8> payload{0, 0x80, 0x57, 0x03, 0, 0, 0, 0};
  EXPECT_EQ(extract(payload, {13, 13, true, false}), 0x1ABCU);
}

TEST(Bits, MotorolaBigEndian) {
  // @0 start 7 length 16: byte 0 holds the high byte.
  const std::array<std::uint8_t, 8> a{0x12, 0x34, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(extract(a, {7, 16, false, false}), 0x1234U);
  // @0 start 3 length 12: byte 0 bits 3..0 (0x5) then all of byte 1 (0x3C).
  const std::array<std::uint8_t, 8> b{0xA5, 0x3C, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(extract(b, {3, 12, false, false}), 0x53CU);
  // GM's LKASteeringCmd : 2|11@0- : byte 0 bits 2..0, then byte 1.
  const std::array<std::uint8_t, 8> c{0x0D, 0xFF, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(extract(c, {2, 11, false, true}), 0x5FFU);
  // A field starting mid-byte and ending mid-byte: start 12 (byte 1 bit 4) length 8:
  // byte 1 bits 4..0 (5 bits) then byte 2 bits 7..5 (3 bits).
  const std::array<std::uint8_t, 8> d{0, 0x1B, 0xA0, 0, 0, 0, 0, 0};
  EXPECT_EQ(extract(d, {12, 8, false, false}), (0x1BU << 3) | 0x5U);
}

TEST(Bits, SignedFieldsAreTwosComplement) {
  EXPECT_EQ(to_signed({0, 12, true, true}, 0xFFF), -1);
  EXPECT_EQ(to_signed({0, 16, true, true}, 0x8000), -32768);
  EXPECT_EQ(to_signed({0, 16, true, true}, 0x7FFF), 32767);
  EXPECT_EQ(to_signed({0, 16, true, false}, 0x8000), 0x8000);
  EXPECT_EQ(to_signed({0, 1, true, true}, 1), -1);
}

TEST(Bits, InsertWritesOnlyTheFieldAndRoundTrips) {
  for (const BitField field : {BitField{13, 13, true, true}, BitField{3, 12, false, false},
                               BitField{60, 4, true, false}, BitField{63, 8, false, false}}) {
    std::array<std::uint8_t, 8> payload{};
    payload.fill(0xFF);
    ASSERT_TRUE(insert_bits(payload, field, 0));
    std::uint64_t raw = 1;
    ASSERT_TRUE(extract_bits(payload, field, raw));
    EXPECT_EQ(raw, 0U);
    ASSERT_TRUE(insert_bits(payload, field, 0xA5A5));
    ASSERT_TRUE(extract_bits(payload, field, raw));
    EXPECT_EQ(raw, 0xA5A5U & ((1U << field.length) - 1));
    // Every bit outside the field is still set.
    std::array<std::uint8_t, 8> mask{};
    ASSERT_TRUE(insert_bits(mask, field, ~std::uint64_t{0}));
    for (std::size_t i = 0; i < 8; ++i) {
      EXPECT_EQ(payload[i] | mask[i], 0xFF) << "byte " << i;
    }
  }
}

TEST(Bits, FieldsOutsideThePayloadAreRefused) {
  std::array<std::uint8_t, 2> payload{0xAA, 0x55};
  std::uint64_t raw = 7;
  EXPECT_FALSE(extract_bits(payload, {12, 8, true, false}, raw));
  EXPECT_EQ(raw, 7U);
  EXPECT_FALSE(extract_bits(payload, {7, 24, false, false}, raw));
  EXPECT_FALSE(insert_bits(payload, {12, 8, true, false}, 0));
  EXPECT_EQ(payload[1], 0x55);  // untouched
  EXPECT_FALSE(extract_bits(payload, {0, 0, true, false}, raw));
  EXPECT_FALSE(extract_bits(payload, {0, 65, true, false}, raw));
}

TEST(Bits, BytesTouched) {
  EXPECT_EQ(bytes_touched({56, 8, true, false}), 1U << 7);
  EXPECT_EQ(bytes_touched({13, 13, true, false}), 0b1110U);
  EXPECT_EQ(bytes_touched({3, 12, false, false}), 0b11U);
}

}  // namespace
}  // namespace zeus::envelope
