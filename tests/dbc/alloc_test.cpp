// The hot decode path allocates nothing: a counting global operator new (this binary only)
// around decode() of plain and multiplexed messages.
#include <gtest/gtest.h>

#include <random>

#include "zeus/dbc/codec.hpp"
#include "zeus/dbc/parser.hpp"
#include "zeus/testing/counting_new.hpp"

namespace zeus::dbc {
namespace {

TEST(DbcAllocation, DecodeAllocatesNothing) {
  const char* text =
      "BO_ 1 Plain: 8 E\n"
      " SG_ A : 0|12@1+ (0.1,0) [0|0] \"\" E\n"
      " SG_ B : 23|12@0- (1,-5) [0|0] \"\" E\n"
      " SG_ C : 40|24@1- (1,0) [0|0] \"\" E\n"
      "BO_ 2 Muxed: 64 E\n"
      " SG_ Sel M : 0|8@1+ (1,0) [0|0] \"\" E\n"
      " SG_ X m1 : 8|64@1+ (1,0) [0|0] \"\" E\n"
      " SG_ Y m2 : 8|32@0- (1,0) [0|0] \"\" E\n"
      " SG_ Z : 500|12@1+ (1,0) [0|0] \"\" E\n"
      "VAL_ 1 A 0 \"zero\" 1 \"one\" ;\n";
  ParseResult r = parse_string(text);
  ASSERT_TRUE(r.ok()) << r.error_message();
  const Database& db = r.value();
  std::array<DecodedSignal, 8> out{};
  std::array<std::uint8_t, 64> payload{};
  std::mt19937_64 rng(1);
  std::size_t present = 0;
  const std::size_t before = zeus::testing::allocations();
  for (int i = 0; i < 10000; ++i) {
    for (auto& b : payload) b = static_cast<std::uint8_t>(rng());
    payload[0] = static_cast<std::uint8_t>(i % 3);
    const Message* m = db.find_message(static_cast<std::uint32_t>(1 + i % 2), false);
    present += decode(*m, std::span<const std::uint8_t>(payload.data(), m->length), out);
    present += m->signals[0].choice_label(out[0].raw_bits).size();
  }
  const std::size_t allocations = zeus::testing::allocations() - before;
  EXPECT_EQ(allocations, 0U);
  EXPECT_GT(present, 10000U);
  // The counter itself works: a vector-returning decode does allocate.
  const std::size_t mark = zeus::testing::allocations();
  auto vec = decode(db.messages[0], payload);
  EXPECT_GT(zeus::testing::allocations(), mark);
  EXPECT_EQ(vec.size(), 3U);
}

}  // namespace
}  // namespace zeus::dbc
