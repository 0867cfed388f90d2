#include "zeus/envelope/recording.hpp"

#include <gtest/gtest.h>

#include "zeus/envelope/error.hpp"

namespace zeus::envelope {
namespace {

std::string error_of(const char* text) {
  try {
    parse_recording(text, "r.log");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Recording, ReadsCandumpLogLinesWithDirectionMarks) {
  const Recording r = parse_recording(
      "# comment\n"
      "(1797202445.163096) bench 061#E8030000000000A4 T\n"
      "\n"
      "(1797202445.163100) bench 102#0000 R\r\n"
      "(0.000000001) can0 18DAF110#01.02\n"
      "(1.5) vcan0 20000004#0000000000000000\n"
      "(2.000001) vcan0 123#R3\n"
      "(3.000000) vcan0 7FF##10102\n",
      "r.log");
  ASSERT_EQ(r.frames.size(), 6U);
  const auto& tx = r.frames[0];
  EXPECT_EQ(tx.line, 2);
  EXPECT_EQ(tx.stamp_ns, 1797202445163096000);
  EXPECT_EQ(tx.interface, "bench");
  EXPECT_EQ(tx.id, 0x61U);
  EXPECT_EQ(tx.length, 8);
  EXPECT_EQ(tx.data[0], 0xE8);
  EXPECT_EQ(tx.data[7], 0xA4);
  EXPECT_EQ(tx.direction, Direction::kTransmitted);
  EXPECT_EQ(r.frames[1].direction, Direction::kReceived);
  EXPECT_EQ(r.frames[1].line, 4);
  EXPECT_EQ(r.frames[2].stamp_ns, 1);
  EXPECT_TRUE(r.frames[2].extended);
  EXPECT_EQ(r.frames[2].id, 0x18DAF110U);
  EXPECT_EQ(r.frames[2].length, 2);
  EXPECT_EQ(r.frames[2].direction, Direction::kUnknown);
  EXPECT_TRUE(r.frames[3].error);
  EXPECT_EQ(r.frames[3].stamp_ns, 1'500'000'000);
  EXPECT_TRUE(r.frames[4].remote);
  EXPECT_EQ(r.frames[4].length, 3);
  EXPECT_TRUE(r.frames[5].fd);
  EXPECT_EQ(r.frames[5].length, 2);
}

TEST(Recording, FormatRoundTrips) {
  const char* line = "(1797202445.163096) bench 061#E8030000000000A4 T";
  const Recording r = parse_recording(line, "r.log");
  EXPECT_EQ(format_frame(r.frames[0]), line);
  const Recording ext = parse_recording("(1.000002) can0 18DAF110#0102 R", "r.log");
  EXPECT_EQ(format_frame(ext.frames[0]), "(1.000002) can0 18DAF110#0102 R");
}

TEST(Recording, BadLinesNameFileLineAndColumn) {
  EXPECT_EQ(error_of("(1.0) can0 061#00\n1.0 can0 061#00\n"),
            "r.log:2:1: expected '(' and a timestamp, found '1.0 can0 061#00'");
  EXPECT_EQ(
      error_of("(1.0) can0 61#00\n"),
      "r.log:1:12: expected a CAN id of 3 (standard) or 8 (extended) hex digits, found '61#00'");
  EXPECT_EQ(error_of("(1.0) can0 061#0G\n"),
            "r.log:1:16: expected two hex digits per data byte, found '0G'");
  EXPECT_EQ(error_of("(1.0) can0 061#00 X\n"),
            "r.log:1:19: expected end of line or a direction T/R, found 'X'");
  EXPECT_EQ(error_of("(1.0) can0 061#000000000000000000\n"),
            "r.log:1:32: expected at most 8 data bytes, found '00'");
  EXPECT_EQ(error_of("(1.0)\n"), "r.log:1:6: expected an interface name, found 'end of line'");
  EXPECT_EQ(error_of("(1.1234567890) c 061#\n"),
            "r.log:1:13: expected at most 9 decimals, found '0) c 061#'");
}

TEST(Recording, MissingFileIsAnInputError) {
  EXPECT_THROW(read_recording("/nonexistent/bus.log"), InputError);
}

}  // namespace
}  // namespace zeus::envelope
