// Codec: hand-derived vectors (CAN FD 64 bytes, both byte orders, 64-bit raws, floats),
// multiplexed encode rules, range errors, padding.
#include "zeus/dbc/codec.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>

#include "zeus/dbc/parser.hpp"

namespace zeus::dbc {
namespace {

Database load(const char* text) {
  ParseResult r = parse_string(text);
  EXPECT_TRUE(r.ok()) << r.error_message();
  return r.ok() ? std::move(*r.database) : Database{};
}

constexpr const char* kCodecDbc = R"(
BO_ 1 Fd: 64 E
 SG_ Head : 0|8@1+ (1,0) [0|0] "" E
 SG_ Tail : 504|8@1+ (1,0) [0|0] "" E
 SG_ BigTail : 487|16@0+ (1,0) [0|0] "" E
 SG_ Wide : 256|64@1+ (1,0) [0|0] "" E
 SG_ WideSigned : 323|64@1- (1,0) [0|0] "" E

BO_ 2 Scaled: 8 E
 SG_ Speed : 0|16@1+ (0.01,-10) [-10|500] "m/s" E
 SG_ Torque : 23|12@0- (0.5,0) [-1024|1023.5] "Nm" E
 SG_ Gear : 32|3@1+ (1,0) [0|4] "" E
 SG_ F32 : 40|8@1+ (1,0) [0|0] "" E

BO_ 3 Floats: 8 E
 SG_ D : 0|64@1- (1,0) [0|0] "" E

BO_ 4 Floats32: 8 E
 SG_ A : 0|32@1- (1,0) [0|0] "" E
 SG_ B : 39|32@0- (2,1) [0|0] "" E

BO_ 5 Mux: 8 E
 SG_ Sel M : 0|8@1+ (1,0) [0|0] "" E
 SG_ Common : 56|8@1+ (1,0) [0|0] "" E
 SG_ OnlyOne m1 : 8|16@1+ (1,0) [0|0] "" E
 SG_ OnlyTwo m2 : 8|8@1- (1,0) [0|0] "" E

SIG_VALTYPE_ 3 D : 2;
SIG_VALTYPE_ 4 A : 1;
SIG_VALTYPE_ 4 B : 1;
VAL_ 2 Gear 0 "P" 1 "R" 2 "N" 3 "D" ;
BA_DEF_ BO_ "VFrameFormat" ENUM "StandardCAN","ExtendedCAN","StandardCAN_FD","ExtendedCAN_FD";
BA_ "VFrameFormat" BO_ 1 2;
)";

class DbcCodec : public ::testing::Test {
 protected:
  Database db = load(kCodecDbc);
  const Message& msg(const char* name) { return *db.find_message(name); }
};

TEST_F(DbcCodec, CanFd64BytesBothByteOrdersAnd64BitRaws) {
  const Message& m = msg("Fd");
  EXPECT_TRUE(m.fd);
  std::array<std::uint8_t, 64> p{};
  p[0] = 0xA5;
  p[63] = 0x5A;
  // BigTail: big endian, MSB at bit 487 = byte 60 bit 7, 16 bits -> bytes 60..61.
  p[60] = 0x12;
  p[61] = 0x34;
  // Wide: bytes 32..39 little endian.
  for (int i = 0; i < 8; ++i) p[32 + i] = static_cast<std::uint8_t>(0xF0 + i);
  // WideSigned: starts at bit 323 = byte 40 bit 3, 64 bits -> spans 9 bytes (40..48).
  // Value -2 = 0xFFFF...FE: bit 323 is 0, bits 324..386 are 1.
  p[40] = 0xF0;
  for (int i = 41; i < 48; ++i) p[i] = 0xFF;
  p[48] = 0x07;
  const auto d = decode(m, p);
  EXPECT_EQ(d[0].raw_bits, 0xA5U);
  EXPECT_EQ(d[1].raw_bits, 0x5AU);
  EXPECT_EQ(d[2].raw_bits, 0x1234U);
  EXPECT_EQ(d[3].raw_unsigned(), 0xF7F6F5F4F3F2F1F0ULL);
  EXPECT_EQ(d[4].raw_signed(), -2);
  EXPECT_DOUBLE_EQ(d[4].physical, -2.0);

  const std::array<SignalAssignment, 5> values = {
      SignalAssignment{"Head", 165.0}, SignalAssignment{"Tail", 90.0},
      SignalAssignment{"BigTail", RawValue{0x1234}},
      SignalAssignment{"Wide", RawValue{0xF7F6F5F4F3F2F1F0ULL}},
      SignalAssignment{"WideSigned", RawValue{static_cast<std::uint64_t>(-2)}}};
  auto frame = encode_frame(m, values);
  ASSERT_TRUE(frame.ok()) << frame.error_message();
  EXPECT_TRUE(frame->fd);
  EXPECT_EQ(frame->len, 64);
  EXPECT_TRUE(std::equal(p.begin(), p.end(), frame->data.begin()));
}

TEST_F(DbcCodec, ScaledSignalsAndChoices) {
  const Message& m = msg("Scaled");
  const std::array<SignalAssignment, 3> values = {SignalAssignment{"Speed", 2.5},
                                                  SignalAssignment{"Torque", -3.5},
                                                  SignalAssignment{"Gear", std::string_view("D")}};
  auto frame = encode_frame(m, values);
  ASSERT_TRUE(frame.ok()) << frame.error_message();
  // Speed raw (2.5+10)/0.01 = 1250 = 0x04E2 LE; Torque raw -7 = 0xFF9 in 12 bits, big endian
  // MSB at bit 23: byte2 = 0xFF, byte3 high nibble = 0x9; Gear 3 in byte 4.
  const std::array<std::uint8_t, 8> expected = {0xE2, 0x04, 0xFF, 0x90, 0x03, 0, 0, 0};
  EXPECT_TRUE(std::equal(expected.begin(), expected.end(), frame->data.begin()));
  const auto d = decode(m, frame->payload());
  EXPECT_NEAR(d[0].physical, 2.5, 1e-12);
  EXPECT_EQ(d[1].raw_signed(), -7);
  EXPECT_DOUBLE_EQ(d[1].physical, -3.5);
  EXPECT_EQ(m.signals[2].choice_label(d[2].raw_bits), "D");
}

TEST_F(DbcCodec, RangeErrorsNameSignalValueAndRange) {
  const Message& m = msg("Scaled");
  const std::array<SignalAssignment, 1> high = {SignalAssignment{"Speed", 600.0}};
  auto r = encode_frame(m, high);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error_message(),
            "message 'Scaled': signal 'Speed': value 600 outside range [-10, 500]");
  EncodeOptions unchecked;
  unchecked.check_range = false;
  EXPECT_TRUE(encode_frame(m, high, unchecked).ok());  // 600 still fits 16 bits raw

  const std::array<SignalAssignment, 1> huge = {SignalAssignment{"Speed", 1000.0}};
  auto overflow = encode_frame(m, huge, unchecked);
  ASSERT_FALSE(overflow.ok());
  EXPECT_NE(overflow.error_message().find("does not fit 16-bit unsigned raw range [0, 65535]"),
            std::string::npos)
      << overflow.error_message();

  const std::array<SignalAssignment, 1> nan = {SignalAssignment{"Torque", std::nan("")}};
  EXPECT_NE(encode_frame(m, nan).error_message().find("is not finite"), std::string::npos);
  const std::array<SignalAssignment, 1> bad_choice = {
      SignalAssignment{"Gear", std::string_view("Sport")}};
  EXPECT_EQ(encode_frame(m, bad_choice).error_message(),
            "message 'Scaled': signal 'Gear': no choice 'Sport' (choices: P, R, N, D)");
  const std::array<SignalAssignment, 1> unknown = {SignalAssignment{"Nope", 1.0}};
  EXPECT_EQ(encode_frame(m, unknown).error_message(), "message 'Scaled' has no signal 'Nope'");
  const std::array<SignalAssignment, 1> raw = {SignalAssignment{"Gear", RawValue{8}}};
  EXPECT_NE(encode_frame(m, raw).error_message().find("does not fit 3 bits"), std::string::npos);
}

TEST_F(DbcCodec, FloatSignalsUseIeeeBits) {
  // 1.5 as a double is 0x3FF8000000000000, little endian in bytes 0..7.
  const std::array<std::uint8_t, 8> d_bytes = {0, 0, 0, 0, 0, 0, 0xF8, 0x3F};
  const auto d = decode(msg("Floats"), d_bytes);
  EXPECT_EQ(d[0].raw_bits, 0x3FF8000000000000ULL);
  EXPECT_EQ(d[0].physical, 1.5);
  // A = 0.25f (0x3E800000, LE bytes 0..3); B big endian from bit 39 (byte 4..7) = -2.0f
  // (0xC0000000), physical = -2 * 2 + 1 = -3.
  const std::array<std::uint8_t, 8> f_bytes = {0x00, 0x00, 0x80, 0x3E, 0xC0, 0x00, 0x00, 0x00};
  const auto f = decode(msg("Floats32"), f_bytes);
  EXPECT_EQ(f[0].physical, 0.25);
  EXPECT_EQ(f[1].raw_bits, 0xC0000000U);
  EXPECT_EQ(f[1].physical, -3.0);
  const std::array<SignalAssignment, 2> values = {SignalAssignment{"A", 0.25},
                                                  SignalAssignment{"B", -3.0}};
  auto frame = encode_frame(msg("Floats32"), values);
  ASSERT_TRUE(frame.ok()) << frame.error_message();
  EXPECT_TRUE(std::equal(f_bytes.begin(), f_bytes.end(), frame->data.begin()));
}

TEST_F(DbcCodec, MultiplexedDecodeAndEncodeRules) {
  const Message& m = msg("Mux");
  const std::array<std::uint8_t, 8> one = {1, 0x34, 0x12, 0, 0, 0, 0, 0x77};
  auto d = decode(m, one);
  EXPECT_TRUE(d[0].present);
  EXPECT_TRUE(d[1].present);
  EXPECT_TRUE(d[2].present);
  EXPECT_EQ(d[2].raw_bits, 0x1234U);
  EXPECT_FALSE(d[3].present);
  const std::array<std::uint8_t, 8> two = {2, 0xFE, 0, 0, 0, 0, 0, 0};
  d = decode(m, two);
  EXPECT_FALSE(d[2].present);
  EXPECT_EQ(d[3].raw_signed(), -2);
  const std::array<std::uint8_t, 8> none = {9, 0xFE, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(decode(m, none, std::span<DecodedSignal>(d)), 2U);  // Sel and Common only

  EncodeOptions strict;
  strict.strict = true;
  const std::array<SignalAssignment, 3> wrong_branch = {SignalAssignment{"Sel", 1.0},
                                                        SignalAssignment{"Common", 1.0},
                                                        SignalAssignment{"OnlyTwo", 1.0}};
  EXPECT_EQ(encode_frame(m, wrong_branch, strict).error_message(),
            "message 'Mux': signal 'OnlyTwo' is not selected by multiplexor 'Sel'");
  const std::array<SignalAssignment, 2> missing = {SignalAssignment{"Sel", 1.0},
                                                   SignalAssignment{"Common", 1.0}};
  EXPECT_EQ(encode_frame(m, missing, strict).error_message(),
            "message 'Mux': signal 'OnlyOne' is not assigned");
  const std::array<SignalAssignment, 3> good = {SignalAssignment{"Sel", 2.0},
                                                SignalAssignment{"Common", 119.0},
                                                SignalAssignment{"OnlyTwo", -2.0}};
  auto frame = encode_frame(m, good, strict);
  ASSERT_TRUE(frame.ok()) << frame.error_message();
  const std::array<std::uint8_t, 8> expected = {2, 0xFE, 0, 0, 0, 0, 0, 0x77};
  EXPECT_TRUE(std::equal(expected.begin(), expected.end(), frame->data.begin()));
}

TEST_F(DbcCodec, PaddingOnesFillsOnlyUncoveredBits) {
  EncodeOptions ones;
  ones.padding_ones = true;
  const std::array<SignalAssignment, 3> values = {SignalAssignment{"Sel", 2.0},
                                                  SignalAssignment{"Common", 0.0},
                                                  SignalAssignment{"OnlyTwo", 0.0}};
  auto frame = encode_frame(msg("Mux"), values, ones);
  ASSERT_TRUE(frame.ok()) << frame.error_message();
  const std::array<std::uint8_t, 8> expected = {2, 0, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0};
  EXPECT_TRUE(std::equal(expected.begin(), expected.end(), frame->data.begin()));
}

TEST_F(DbcCodec, ShortPayloadMarksSignalsAbsent) {
  const Message& m = msg("Scaled");
  const std::array<std::uint8_t, 3> short_payload = {0xE2, 0x04, 0xFF};
  const auto d = decode(m, short_payload);
  EXPECT_TRUE(d[0].present);
  EXPECT_FALSE(d[1].present);  // Torque needs byte 3
  EXPECT_FALSE(d[2].present);
  EXPECT_EQ(d[1].raw_bits, 0U);
}

}  // namespace
}  // namespace zeus::dbc
