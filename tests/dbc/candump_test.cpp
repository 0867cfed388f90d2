// candump formats: every documented line shape, writer/reader round trips, precise errors.
#include "zeus/dbc/candump.hpp"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

namespace zeus::dbc {
namespace {

CandumpRecord parse_ok(std::string_view line) {
  auto r = parse_candump_line(line);
  EXPECT_TRUE(r.ok()) << line << ": " << (r.ok() ? "" : r.error_message());
  return r.ok() ? r.value() : CandumpRecord{};
}

TEST(Candump, LogFormat) {
  const auto r = parse_ok("(1579857014.345944) can0 1F0#804A0F0000000000");
  EXPECT_TRUE(r.has_stamp);
  EXPECT_EQ(r.frame.stamp_ns, 1579857014345944000LL);
  EXPECT_EQ(r.interface, "can0");
  EXPECT_EQ(r.frame.id, 0x1F0U);
  EXPECT_FALSE(r.frame.extended);
  ASSERT_EQ(r.frame.len, 8);
  EXPECT_EQ(r.frame.data[0], 0x80);
  EXPECT_EQ(r.frame.data[1], 0x4A);
  EXPECT_EQ(r.frame.data[2], 0x0F);
}

TEST(Candump, ExtendedFdRemoteAndErrorFrames) {
  auto r = parse_ok("(0.5) vcan0 1ABCDEF0#11.22.33");
  EXPECT_TRUE(r.frame.extended);
  EXPECT_EQ(r.frame.id, 0x1ABCDEF0U);
  EXPECT_EQ(r.frame.len, 3);
  EXPECT_EQ(r.frame.stamp_ns, 500000000);
  r = parse_ok("(1.000001) can1 123##3112233445566778899AABBCC");
  EXPECT_TRUE(r.frame.fd);
  EXPECT_TRUE(r.frame.brs);
  EXPECT_TRUE(r.frame.esi);
  EXPECT_EQ(r.frame.len, 12);
  EXPECT_EQ(r.frame.data[11], 0xCC);
  r = parse_ok("can0 123#R");
  EXPECT_TRUE(r.frame.remote);
  EXPECT_EQ(r.frame.len, 0);
  r = parse_ok("123#R5");
  EXPECT_TRUE(r.frame.remote);
  EXPECT_EQ(r.frame.len, 5);
  EXPECT_TRUE(r.interface.empty());
  r = parse_ok("(2.0) can0 20000080#0000000000000000");
  EXPECT_TRUE(r.frame.error);
  EXPECT_EQ(r.frame.id, 0x80U);
  EXPECT_FALSE(r.frame.extended);
}

TEST(Candump, PlainAndTimestampedFormats) {
  auto r = parse_ok("  vcan0  1F0   [8]  80 4A 0F 00 00 00 00 00");
  EXPECT_FALSE(r.has_stamp);
  EXPECT_EQ(r.interface, "vcan0");
  EXPECT_EQ(r.frame.len, 8);
  EXPECT_EQ(r.frame.data[1], 0x4A);
  r = parse_ok("(000.001234)  vcan0  12345678   [2]  AB CD   '..'");
  EXPECT_EQ(r.frame.stamp_ns, 1234000);
  EXPECT_TRUE(r.frame.extended);
  EXPECT_EQ(r.frame.data[1], 0xCD);
  r = parse_ok(
      "(2020-01-24 10:10:14.345944)  can0  123  [12]  01 02 03 04 05 06 07 08 09 0A 0B 0C");
  EXPECT_TRUE(r.frame.fd);
  EXPECT_EQ(r.frame.len, 12);
  // 2020-01-24 is day 18285 since the epoch (UTC).
  EXPECT_EQ(r.frame.stamp_ns,
            (18285LL * 86400 + 10 * 3600 + 10 * 60 + 14) * 1000000000LL + 345944000LL);
  r = parse_ok("  can0  123   [2]  remote request");
  EXPECT_TRUE(r.frame.remote);
  EXPECT_EQ(r.frame.len, 2);
  r = parse_ok("  can0  20000004   [8]  00 04 00 00 00 00 00 00   ERRORFRAME");
  EXPECT_TRUE(r.frame.error);
}

struct BadLine {
  const char* line;
  const char* error;
};

class CandumpErrors : public ::testing::TestWithParam<BadLine> {};

TEST_P(CandumpErrors, SayWhereAndWhat) {
  auto r = parse_candump_line(GetParam().line);
  ASSERT_FALSE(r.ok()) << GetParam().line;
  EXPECT_EQ(r.error_message(), GetParam().error);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CandumpErrors,
    ::testing::Values(
        BadLine{"(123.4 can0 1F0#00", "col 7: expected ')', found ' '"},
        BadLine{"(1.0) can0 1F0#0", "col 16: expected two hex digits per data byte, found '0'"},
        BadLine{"(1.0) can0 1F0#001122334455667788",
                "col 32: expected at most 8 data bytes (use ## for CAN FD), found '88'"},
        BadLine{"(1.0) can0 1234#00",
                "col 12: expected a CAN id of 3 (standard) or 8 (extended) hex digits, found "
                "'1234#00'"},
        BadLine{"(1.0) can0 FFF#00", "col 12: expected a standard id up to 7FF, found 'FFF#00'"},
        BadLine{"(1.0) can0 123##1112233445566778899",
                "col 36: CAN FD length 9 is not one of 0-8, 12, 16, 20, 24, 32, 48, 64"},
        BadLine{"  vcan0  1F0   [8]  80 4A",
                "col 26: expected data byte 3 of 8, found end of line"},
        BadLine{"  vcan0  1F0   8  80", "col 16: expected '[' and the payload length, found '8'"},
        BadLine{"  vcan0  1F0   [2]  80 4A 0F",
                "col 27: expected end of the 2 data bytes of [2], found '0F'"},
        BadLine{"  vcan0  1F0   [0]  80",
                "col 21: expected end of the 0 data bytes of [0], found '80'"},
        BadLine{"(1.0) can0 1F0#00 junk", "col 19: expected end of line, found 'junk'"},
        BadLine{"(15798345944) can0 1F0#00",
                "col 2: timestamp 15798345944 s is out of range (at most 9223372035 s)"},
        BadLine{"(2263-01-01 00:00:00.0) can0 1F0#00",
                "col 2: timestamp 9246182400 s is out of range (at most 9223372035 s)"},
        BadLine{"(1864-01-24 10:10:14.345944) can0 1F0#00",
                "col 2: year 1864 is before 1970 (candump stamps are Unix time)"}),
    [](const auto& param_info) { return "case" + std::to_string(param_info.index); });

TEST(Candump, WriterReaderRoundTripInEveryFormat) {
  std::mt19937_64 rng(3);
  std::vector<CanFrame> frames;
  std::int64_t stamp = 1700000000LL * 1000000000LL;
  for (int i = 0; i < 300; ++i) {
    CanFrame f;
    f.extended = (rng() & 1) != 0;
    f.id = static_cast<std::uint32_t>(rng()) & (f.extended ? 0x1FFFFFFFU : 0x7FFU);
    const int kind = static_cast<int>(rng() % 10);
    if (kind == 0) {
      f.remote = true;
      f.len = static_cast<std::uint8_t>(rng() % 9);
    } else if (kind < 3) {
      f.fd = true;
      f.brs = (rng() & 1) != 0;
      constexpr std::array<std::uint8_t, 8> lens = {0, 5, 8, 12, 20, 32, 48, 64};
      f.len = lens[rng() % lens.size()];
    } else {
      f.len = static_cast<std::uint8_t>(rng() % 9);
    }
    if (!f.remote) {
      for (std::size_t k = 0; k < f.len; ++k) f.data[k] = static_cast<std::uint8_t>(rng());
    }
    stamp += static_cast<std::int64_t>(rng() % 5000000) * 1000;  // whole microseconds
    f.stamp_ns = stamp;
    frames.push_back(f);
  }
  for (CandumpFormat format : {CandumpFormat::kLog, CandumpFormat::kPlain, CandumpFormat::kAbsolute,
                               CandumpFormat::kZero, CandumpFormat::kDelta, CandumpFormat::kDate}) {
    std::stringstream text;
    CandumpWriter writer(text, format);
    for (const CanFrame& f : frames) writer.write(f, "vcan0");
    CandumpReader reader(text, "mem");
    std::int64_t previous = 0;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      auto next = reader.next();
      ASSERT_TRUE(next.has_value()) << static_cast<int>(format) << " frame " << i;
      ASSERT_TRUE(next->ok()) << next->error_message();
      CanFrame expected = frames[i];
      if (format != CandumpFormat::kLog) expected.brs = false;  // plain text drops FD flags
      EXPECT_TRUE(next->value().frame == expected) << static_cast<int>(format) << " frame " << i;
      EXPECT_EQ(next->value().interface, "vcan0");
      std::int64_t got = next->value().frame.stamp_ns;
      if (format == CandumpFormat::kZero) got += frames[0].stamp_ns;
      if (format == CandumpFormat::kDelta) got += (i == 0 ? frames[0].stamp_ns : previous);
      if (format != CandumpFormat::kPlain) {
        EXPECT_EQ(got, frames[i].stamp_ns) << static_cast<int>(format) << " frame " << i;
      }
      previous = frames[i].stamp_ns;
    }
    EXPECT_FALSE(reader.next().has_value());
  }
}

TEST(Candump, ReaderReportsBadLinesAndKeepsGoing) {
  std::stringstream text("# comment\n\n(1.0) can0 1F0#00\n(1.0) can0 XYZ#00\n(2.0) can0 1F1#01\n");
  CandumpReader reader(text, "log.txt");
  auto a = reader.next();
  ASSERT_TRUE(a && a->ok());
  auto b = reader.next();
  ASSERT_TRUE(b && !b->ok());
  EXPECT_EQ(b->error_message(), "log.txt:4:12: expected a hex CAN id, found 'XYZ#00'");
  auto c = reader.next();
  ASSERT_TRUE(c && c->ok());
  EXPECT_EQ(c->value().frame.id, 0x1F1U);
  EXPECT_FALSE(reader.next().has_value());
}

TEST(Candump, ReaderSkipsAUtf8ByteOrderMark) {
  std::stringstream text("\xEF\xBB\xBF(1.0) can0 1F0#00\n\xEF\xBB\xBF(1.0) can0 1F0#00\n");
  CandumpReader reader(text, "log.txt");
  auto a = reader.next();
  ASSERT_TRUE(a && a->ok()) << a->error_message();
  EXPECT_EQ(a->value().frame.id, 0x1F0U);
  auto b = reader.next();  // only at the start of the file
  ASSERT_TRUE(b && !b->ok());
}

}  // namespace
}  // namespace zeus::dbc
