// Property test: thousands of random layouts (both byte orders, 1-64 bits, signed, frames up
// to 64 bytes) against a naive bit-by-bit reference written here, independent of the codec.
#include <gtest/gtest.h>

#include <random>

#include "zeus/dbc/codec.hpp"
#include "zeus/dbc/model.hpp"

namespace zeus::dbc {
namespace {

constexpr std::array<std::uint32_t, 15> kLengths = {1,  2,  3,  4,  5,  6,  7, 8,
                                                    12, 16, 20, 24, 32, 48, 64};

// The DBC bit numbering walked one bit at a time: Intel goes up from the LSB; Motorola goes
// from the MSB down within a byte, then to bit 7 of the next byte.
std::uint32_t next_bit(const Signal& s, std::uint32_t bit) {
  if (s.byte_order == ByteOrder::kLittleEndian) return bit + 1;
  return bit % 8 == 0 ? bit + 15 : bit - 1;
}

std::uint64_t naive_extract(const Signal& s, const std::vector<std::uint8_t>& p) {
  std::uint64_t v = 0;
  std::uint32_t bit = s.start_bit;
  for (std::uint32_t k = 0; k < s.length; ++k) {
    const std::uint64_t b = (p[bit / 8] >> (bit % 8)) & 1U;
    if (s.byte_order == ByteOrder::kLittleEndian) {
      v |= b << k;
    } else {
      v = (v << 1) | b;
    }
    bit = next_bit(s, bit);
  }
  if (s.is_signed && s.length < 64 && ((v >> (s.length - 1)) & 1U) != 0) {
    v |= ~std::uint64_t{0} << s.length;
  }
  return v;
}

// Which payload bits the signal covers, by the same naive walk.
std::vector<bool> naive_coverage(const Signal& s, std::size_t bytes) {
  std::vector<bool> cover(bytes * 8, false);
  std::uint32_t bit = s.start_bit;
  for (std::uint32_t k = 0; k < s.length; ++k) {
    cover[bit] = true;
    bit = next_bit(s, bit);
  }
  return cover;
}

struct Layout {
  Database db;
  const Message& message() const { return db.messages[0]; }
  const Signal& signal() const { return db.messages[0].signals[0]; }
};

Layout random_layout(std::mt19937_64& rng) {
  Layout layout;
  Message m;
  m.name = "M";
  m.id = 1;
  m.length = kLengths[rng() % kLengths.size()];
  const std::uint32_t bits = m.length * 8;
  Signal s;
  s.name = "S";
  s.length = static_cast<std::uint32_t>(1 + rng() % std::min<std::uint32_t>(64, bits));
  s.byte_order = (rng() & 1) != 0 ? ByteOrder::kBigEndian : ByteOrder::kLittleEndian;
  s.is_signed = (rng() & 1) != 0;
  const auto first = static_cast<std::uint32_t>(rng() % (bits - s.length + 1));
  // For Motorola, `first` is the MSB's position counting from byte 0 bit 7.
  s.start_bit = s.byte_order == ByteOrder::kLittleEndian ? first : (first / 8) * 8 + 7 - first % 8;
  s.factor = 1.0 + static_cast<double>(rng() % 100) / 8.0;
  s.offset = static_cast<double>(static_cast<int>(rng() % 200) - 100);
  m.signals.push_back(s);
  layout.db.messages.push_back(std::move(m));
  layout.db.finalize();
  return layout;
}

std::uint64_t random_raw(std::mt19937_64& rng, const Signal& s) {
  std::uint64_t v = rng();
  if (s.length < 64) v &= (std::uint64_t{1} << s.length) - 1;
  if (s.is_signed && s.length < 64 && ((v >> (s.length - 1)) & 1U) != 0) {
    v |= ~std::uint64_t{0} << s.length;  // the codec reports signed raws sign-extended
  }
  return v;
}

TEST(DbcProperty, DecodeAgreesWithNaiveReference) {
  std::mt19937_64 rng(20261213);
  for (int iter = 0; iter < 20000; ++iter) {
    const Layout layout = random_layout(rng);
    const Signal& s = layout.signal();
    std::vector<std::uint8_t> payload(layout.message().length);
    for (auto& b : payload) b = static_cast<std::uint8_t>(rng());
    std::array<DecodedSignal, 1> out{};
    ASSERT_EQ(decode(layout.message(), payload, out), 1U);
    const std::uint64_t expected = naive_extract(s, payload);
    ASSERT_EQ(out[0].raw_bits, expected)
        << "iter " << iter << " start " << s.start_bit << " len " << s.length
        << (s.byte_order == ByteOrder::kBigEndian ? " BE" : " LE") << (s.is_signed ? " signed" : "")
        << " frame " << layout.message().length;
    const double raw = s.is_signed ? static_cast<double>(static_cast<std::int64_t>(expected))
                                   : static_cast<double>(expected);
    ASSERT_EQ(out[0].physical, raw * s.factor + s.offset);
  }
}

TEST(DbcProperty, EncodeThenDecodeIsIdentityAndTouchesOnlyTheSignal) {
  std::mt19937_64 rng(7);
  for (int iter = 0; iter < 20000; ++iter) {
    const Layout layout = random_layout(rng);
    const Signal& s = layout.signal();
    const std::size_t len = layout.message().length;
    std::vector<std::uint8_t> before(len);
    for (auto& b : before) b = static_cast<std::uint8_t>(rng());
    std::vector<std::uint8_t> after = before;
    const std::uint64_t x = random_raw(rng, s);
    insert_raw(layout.message(), 0, x, after);
    ASSERT_EQ(naive_extract(s, after), x) << "iter " << iter;
    const auto cover = naive_coverage(s, len);
    for (std::size_t bit = 0; bit < len * 8; ++bit) {
      if (cover[bit]) continue;
      ASSERT_EQ((before[bit / 8] >> (bit % 8)) & 1, (after[bit / 8] >> (bit % 8)) & 1)
          << "iter " << iter << ": bit " << bit << " outside the signal changed";
    }
    // Whole-message encode from an exact raw, then decode.
    const std::array<SignalAssignment, 1> value = {SignalAssignment{"S", RawValue{x}}};
    std::vector<std::uint8_t> encoded(len);
    ASSERT_TRUE(encode(layout.message(), value, encoded).ok());
    std::array<DecodedSignal, 1> out{};
    decode(layout.message(), encoded, out);
    ASSERT_EQ(out[0].raw_bits, x) << "iter " << iter;
  }
}

TEST(DbcProperty, PhysicalRoundTripWithinHalfAStep) {
  std::mt19937_64 rng(99);
  for (int iter = 0; iter < 5000; ++iter) {
    const Layout layout = random_layout(rng);
    const Signal& s = layout.signal();
    // Physical values are doubles: raw * factor must stay below 2^53 to invert exactly.
    if (s.length > 44) continue;
    const std::uint64_t x = random_raw(rng, s);
    const double physical = raw_to_physical(s, x);
    auto raw = physical_to_raw(s, physical, false);
    ASSERT_TRUE(raw.ok()) << raw.error_message();
    const std::uint64_t mask = (std::uint64_t{1} << s.length) - 1;
    ASSERT_EQ(*raw, x & mask) << "iter " << iter;
  }
}

}  // namespace
}  // namespace zeus::dbc
