#include "zeus/envelope/dbc_text.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "zeus/envelope/error.hpp"

namespace zeus::envelope {
namespace {

constexpr const char* kText = R"(VERSION ""
BU_: A B
BO_ 96 Cmd: 8 A
 SG_ Angle : 0|16@1- (0.0001,0) [-1|1] "rad" B
 SG_ Mode M : 16|2@1+ (1,0) [0|3] "" B
 SG_ Muxed m1 : 24|8@1+ (1,0) [0|0] "" B
 SG_ Big : 39|12@0+ (0.5,-10) [-10|2037.5] "x" B

CM_ BO_ 96 "A comment over lines
BO_ 1 NotAMessage: 8 A
 SG_ NotASignal : 0|8@1+ (1,0) [0|0] "" B
end";
BO_ 2147484000 Ext: 4 B
 SG_ Flag : 0|1@1+ (1,0) [0|1] "" A
BA_DEF_ BO_ "GenMsgCycleTime" INT 0 10000;
BA_ "GenMsgCycleTime" BO_ 96 20;
BA_ "GenMsgCycleTime" BO_ 2147484000 100;
BA_ "GenSigStartValue" SG_ 96 Angle 0;
)";

TEST(DbcText, ReadsMessagesSignalsAndCycleTimes) {
  const DbcText dbc = parse_dbc_text(kText, "t.dbc");
  ASSERT_EQ(dbc.messages.size(), 2U);  // the BO_ inside the comment is not a message
  const MessageDef* cmd = dbc.find("Cmd");
  ASSERT_NE(cmd, nullptr);
  EXPECT_EQ(cmd->id, 96U);
  EXPECT_FALSE(cmd->extended);
  EXPECT_EQ(cmd->length, 8);
  EXPECT_EQ(cmd->line, 3);
  ASSERT_EQ(cmd->cycle_ms, 20.0);
  ASSERT_EQ(cmd->signals.size(), 4U);
  const SignalDef* angle = cmd->signal("Angle");
  ASSERT_NE(angle, nullptr);
  EXPECT_EQ(angle->bits.start, 0);
  EXPECT_EQ(angle->bits.length, 16);
  EXPECT_TRUE(angle->bits.intel);
  EXPECT_TRUE(angle->bits.is_signed);
  EXPECT_DOUBLE_EQ(angle->factor, 0.0001);
  EXPECT_DOUBLE_EQ(angle->minimum, -1);
  EXPECT_DOUBLE_EQ(angle->maximum, 1);
  EXPECT_DOUBLE_EQ(angle->physical(0xFFFF), -0.0001);
  EXPECT_EQ(cmd->signal("Muxed")->bits.start, 24);
  EXPECT_FALSE(cmd->signal("Muxed")->has_range());
  const SignalDef* big = cmd->signal("Big");
  EXPECT_FALSE(big->bits.intel);
  EXPECT_DOUBLE_EQ(big->offset, -10);
  EXPECT_DOUBLE_EQ(big->physical(4), -8);
  const MessageDef* ext = dbc.find("Ext");
  ASSERT_NE(ext, nullptr);
  EXPECT_TRUE(ext->extended);
  EXPECT_EQ(ext->id, 2147484000U - 0x80000000U);
  EXPECT_EQ(ext->cycle_ms, 100.0);
}

TEST(DbcText, MalformedLinesNameFileLineAndColumn) {
  const auto error = [](const char* text) {
    try {
      parse_dbc_text(text, "bad.dbc");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(
      error("BU_: A\nBO_ 96 Cmd: 8 A\n SG_ X : 0|16@2+ (1,0) [0|0] \"\" A\n"),
      "bad.dbc:3:15: expected byte order 0 (Motorola) or 1 (Intel), found '2+ (1,0) [0|0] \"\" A'");
  EXPECT_EQ(error("BO_ x Cmd: 8 A\n"),
            "bad.dbc:1:5: expected a decimal message id, found 'x Cmd: 8 A'");
  EXPECT_EQ(error(" SG_ X : 0|8@1+ (1,0) [0|0] \"\" A\n"), "bad.dbc:1: SG_ before any BO_");
  EXPECT_EQ(error("BO_ 1 M: 8 A\n SG_ X : 0|0@1+ (1,0) [0|0] \"\" A\n"),
            "bad.dbc:2:12: expected a signal length 1..64, found '0@1+ (1,0) [0|0] \"\" A'");
  EXPECT_EQ(error("BO_ 1 M: 8 A\n SG_ X : 0|8@1+ (1;0) [0|0] \"\" A\n"),
            "bad.dbc:2:19: expected ',' between factor and offset, found ';0) [0|0] \"\" A'");
}

TEST(DbcText, ReadsTheZeusDbwFile) {
  const DbcText dbc = read_dbc_text(std::filesystem::path(ZEUS_SOURCE_DIR) / "dbc/zeus_dbw.dbc");
  const MessageDef* steering = dbc.find("DBW_SteeringCmd");
  ASSERT_NE(steering, nullptr);
  EXPECT_EQ(steering->id, 0x61U);
  EXPECT_EQ(steering->cycle_ms, 10.0);
  const SignalDef* checksum = steering->signal("Checksum");
  ASSERT_NE(checksum, nullptr);
  EXPECT_EQ(checksum->bits.start, 56);
  EXPECT_EQ(checksum->bits.length, 8);
  const MessageDef* wheels = dbc.find("DBW_WheelSpeedReport");
  ASSERT_NE(wheels, nullptr);
  EXPECT_EQ(wheels->signal("WheelSpeedFR")->bits.start, 13);
  EXPECT_EQ(wheels->signal("Counter")->bits.start, 52);
  EXPECT_EQ(dbc.find("DBW_GearCmd")->cycle_ms, 50.0);
  EXPECT_EQ(dbc.messages.size(), 11U);
}

TEST(DbcText, ReadsOpendbcsGmFile) {
  const auto path =
      std::filesystem::path(ZEUS_SHARED_DATA) / "dbc/opendbc_gm/gm_global_a_powertrain.dbc";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not present";
  const DbcText dbc = read_dbc_text(path);
  const MessageDef* lkas = dbc.find("ASCMLKASteeringCmd");
  ASSERT_NE(lkas, nullptr);
  EXPECT_EQ(lkas->id, 0x180U);
  const SignalDef* torque = lkas->signal("LKASteeringCmd");
  ASSERT_NE(torque, nullptr);
  EXPECT_FALSE(torque->bits.intel);
  EXPECT_EQ(torque->bits.start, 2);
  EXPECT_EQ(torque->bits.length, 11);
  EXPECT_TRUE(torque->bits.is_signed);
}

TEST(DbcText, MissingFileIsAnInputError) {
  EXPECT_THROW(read_dbc_text("/nonexistent/x.dbc"), InputError);
}

}  // namespace
}  // namespace zeus::envelope
