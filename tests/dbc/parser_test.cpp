// Parser: grammar coverage, precise errors, strict vs non-strict, encodings, writer round trip.
#include "zeus/dbc/parser.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "zeus/dbc/writer.hpp"

namespace zeus::dbc {
namespace {

constexpr const char* kFull = R"(VERSION "1.2"

NS_ :
	CM_
	BA_DEF_

BS_: 500000:1,2

BU_: ECU1 ECU2
VAL_TABLE_ Gears 2 "Drive" 1 "Neutral" 0 "Park" ;

BO_ 256 Status: 8 ECU1
 SG_ Speed : 0|16@1+ (0.01,0) [0|655.35] "m/s" ECU2
 SG_ Gear : 16|2@1+ (1,0) [0|2] "" ECU2,ECU1
 SG_ Mode M : 23|4@0+ (1,0) [0|15] "" ECU2
 SG_ A m1 : 24|8@1- (0.5,-1) [-65|62.5] "deg" ECU2
 SG_ B m2 : 24|16@1+ (1,0) [0|0] "" ECU2

BO_ 2147484000 Ext: 64 ECU2
 SG_ F : 0|32@1- (1,0) [0|0] "" ECU1
 SG_ D : 64|64@1- (1,0) [0|0] "" ECU1

BO_TX_BU_ 256 : ECU1,ECU2;

EV_ Env1: 0 [0|100] "V" 5 7 DUMMY_NODE_VECTOR0 ECU1,ECU2;

CM_ "The network.";
CM_ BU_ ECU1 "First ECU with a \"quote\" and a \\ backslash";
CM_ BO_ 256 "Status frame
over two lines";
CM_ SG_ 256 Speed "Vehicle speed";
CM_ EV_ Env1 "An env var";
BA_DEF_ BO_ "GenMsgCycleTime" INT 0 65535;
BA_DEF_ SG_ "GenSigStartValue" FLOAT -1e9 1e9;
BA_DEF_ BO_ "VFrameFormat" ENUM "StandardCAN","ExtendedCAN","StandardCAN_FD","ExtendedCAN_FD";
BA_DEF_ "BusType" STRING ;
BA_DEF_REL_ BU_SG_REL_ "SigTimeout" INT 0 1000;
BA_DEF_DEF_ "GenMsgCycleTime" 0;
BA_DEF_DEF_ "VFrameFormat" "StandardCAN";
BA_DEF_DEF_REL_ "SigTimeout" 0;
BA_ "BusType" "CAN FD";
BA_ "GenMsgCycleTime" BO_ 256 20;
BA_ "VFrameFormat" BO_ 2147484000 3;
BA_ "GenSigStartValue" SG_ 256 Speed 100;
BA_REL_ "SigTimeout" BU_SG_REL_ ECU2 SG_ 256 Speed 300;
VAL_ 256 Gear 2 "Drive" 1 "Neutral" 0 "Park" ;
SIG_GROUP_ 256 Grp 1 : Speed Gear;
SIG_VALTYPE_ 2147484000 F : 1;
SIG_VALTYPE_ 2147484000 D : 2;
)";

TEST(DbcParser, ParsesEveryStatementKind) {
  const ParseResult r = parse_string(kFull);
  ASSERT_TRUE(r.ok()) << r.error_message();
  const Database& db = r.value();
  EXPECT_EQ(db.version, "1.2");
  ASSERT_TRUE(db.bus_timing.has_value());
  EXPECT_EQ(db.bus_timing->baudrate, 500000U);
  ASSERT_EQ(db.nodes.size(), 2U);
  EXPECT_EQ(db.nodes[0].comment, "First ECU with a \"quote\" and a \\ backslash");
  ASSERT_EQ(db.value_tables.size(), 1U);
  EXPECT_EQ(db.value_tables[0].choices.size(), 3U);

  const Message* status = db.find_message(256, false);
  ASSERT_NE(status, nullptr);
  EXPECT_EQ(db.find_message("Status"), status);
  EXPECT_EQ(status->comment, "Status frame\nover two lines");
  EXPECT_EQ(status->cycle_time_ms, 20U);
  EXPECT_FALSE(status->fd);
  EXPECT_EQ(status->transmitters, (std::vector<std::string>{"ECU1", "ECU2"}));
  ASSERT_EQ(status->signals.size(), 5U);
  const Signal& speed = status->signals[0];
  EXPECT_DOUBLE_EQ(speed.factor, 0.01);
  EXPECT_EQ(speed.unit, "m/s");
  EXPECT_EQ(speed.initial_raw, 100);
  EXPECT_EQ(speed.comment, "Vehicle speed");
  const Signal& gear = status->signals[1];
  EXPECT_EQ(gear.receivers, (std::vector<std::string>{"ECU2", "ECU1"}));
  EXPECT_EQ(gear.choice_label(1), "Neutral");
  EXPECT_EQ(gear.choice_value("Drive"), 2);
  EXPECT_TRUE(status->signals[2].is_multiplexor);
  EXPECT_EQ(status->signals[2].byte_order, ByteOrder::kBigEndian);
  ASSERT_TRUE(status->signals[3].mux.has_value());
  EXPECT_EQ(status->signals[3].mux->multiplexor, "Mode");
  EXPECT_EQ(status->signals[3].mux->ranges[0].low, 1U);
  EXPECT_TRUE(status->signals[3].is_signed);
  ASSERT_EQ(status->signal_groups.size(), 1U);
  EXPECT_EQ(status->signal_groups[0].signals.size(), 2U);

  const Message* ext = db.find_message(0x160, true);
  ASSERT_NE(ext, nullptr);
  EXPECT_TRUE(ext->extended);
  EXPECT_TRUE(ext->fd);  // VFrameFormat index 3 = ExtendedCAN_FD
  EXPECT_EQ(ext->length, 64U);
  EXPECT_EQ(ext->signals[0].value_type, ValueType::kFloat32);
  EXPECT_EQ(ext->signals[1].value_type, ValueType::kFloat64);
  EXPECT_EQ(db.find_message(0x160, false), nullptr);

  ASSERT_EQ(db.env_vars.size(), 1U);
  EXPECT_EQ(db.env_vars[0].access_nodes.size(), 2U);
  EXPECT_EQ(db.env_vars[0].comment, "An env var");
  EXPECT_EQ(db.comment, "The network.");
  ASSERT_EQ(db.relation_attributes.size(), 1U);
  EXPECT_EQ(db.relation_attributes[0].signal, "Speed");
  EXPECT_EQ(std::get<std::int64_t>(db.relation_attributes[0].value), 300);
  const AttributeDefinition* vff =
      db.find_attribute_definition("VFrameFormat", ObjectKind::kMessage);
  ASSERT_NE(vff, nullptr);
  EXPECT_EQ(vff->enum_values.size(), 4U);
  EXPECT_EQ(std::get<std::string>(*vff->default_value), "StandardCAN");
}

TEST(DbcParser, WriterRoundTripsExactly) {
  const ParseResult first = parse_string(kFull);
  ASSERT_TRUE(first.ok()) << first.error_message();
  const std::string text = write_string(first.value());
  const ParseResult second = parse_string(text);
  ASSERT_TRUE(second.ok()) << second.error_message() << "\n" << text;
  EXPECT_TRUE(second.value() == first.value()) << text;
  EXPECT_EQ(write_string(second.value()), text);  // the writer is a fixed point
}

// A value before its definition (malformed order, found by fuzzing) is typed by the definition
// all the same, so the model does not depend on statement order and the writer's output (which
// puts definitions first) reads back equal.
TEST(DbcParser, AttributeValuesBeforeTheirDefinitionAreTypedByIt) {
  constexpr const char* kText = R"(VERSION ""
BU_: FOO
BO_ 1 M: 8 FOO
 SG_ S : 0|8@1+ (1,0) [0|255] "" FOO
BA_ "Gain" BO_ 1 500;
BA_REL_ "Weight" BU_SG_REL_ FOO SG_ 1 S 7;
BA_DEF_ BO_ "Gain" FLOAT 0 1000;
BA_DEF_REL_ BU_SG_REL_ "Weight" FLOAT 0 10;
)";
  ParseOptions lenient;
  lenient.strict = false;
  const ParseResult first = parse_string(kText, lenient);
  ASSERT_TRUE(first.ok()) << first.error_message();
  const Database& db = first.value();
  ASSERT_EQ(db.messages.size(), 1U);
  ASSERT_NE(db.messages[0].find_attribute("Gain"), nullptr);
  EXPECT_EQ(db.messages[0].find_attribute("Gain")->value, AttributeValue{500.0});
  ASSERT_EQ(db.relation_attributes.size(), 1U);
  EXPECT_EQ(db.relation_attributes[0].value, AttributeValue{7.0});
  const std::string text = write_string(db);
  const ParseResult second = parse_string(text, lenient);
  ASSERT_TRUE(second.ok()) << second.error_message();
  EXPECT_TRUE(second.value() == db) << text;
}

struct BadInput {
  const char* text;
  std::uint32_t line;
  std::uint32_t column;
  const char* message;
};

class DbcParserErrors : public ::testing::TestWithParam<BadInput> {};

TEST_P(DbcParserErrors, NameTheExactPlace) {
  ParseOptions options;
  options.file_name = "bad.dbc";
  const ParseResult r = parse_string(GetParam().text, options);
  ASSERT_FALSE(r.ok());
  ASSERT_FALSE(r.errors.empty());
  const Diagnostic& d = r.errors.front();
  EXPECT_EQ(d.file, "bad.dbc");
  EXPECT_EQ(d.line, GetParam().line) << d.to_string();
  EXPECT_EQ(d.column, GetParam().column) << d.to_string();
  EXPECT_NE(d.message.find(GetParam().message), std::string::npos) << d.to_string();
}

INSTANTIATE_TEST_SUITE_P(
    Cases, DbcParserErrors,
    ::testing::Values(
        BadInput{"abc", 1, 1, "expected a keyword (BO_, SG_, CM_, BA_, ...), found 'abc'"},
        BadInput{"VERSION \"1.0\"\nBO_ dssd\n", 2, 5, "expected a message id, found 'dssd'"},
        BadInput{"BO_ 546 EMV_Stati 8 EMV\n", 1, 19, "expected ':', found '8'"},
        BadInput{"CM_ BO_ \"Foo.\";", 1, 9, "expected a message id, found a string"},
        BadInput{"BO_ 1 M: 8 E\n SG_ S : 0|8@2+ (1,0) [0|0] \"\" E\n", 2, 14,
                 "expected byte order 0 (big endian) or 1 (little endian), found '2'"},
        BadInput{"BO_ 1 M: 8 E\n SG_ S : 0|8@1+ (1,0) [0|0 \"\" E\n", 2, 28,
                 "expected ']', found a string"},
        BadInput{"BO_ 1 M: 8 E\n SG_ S x3 : 0|8@1+ (1,0) [0|0] \"\" E\n", 2, 8,
                 "expected a multiplexer indicator (M, mN or mNM), found 'x3'"},
        BadInput{"CM_ \"never closed;\n", 1, 5, "unterminated string"},
        BadInput{"BO_ 1 M: 1 E\n SG_ S : 8|1@1+ (1,0) [0|0] \"\" E\n", 2, 2,
                 "signal 'S' (start bit 8, length 1, little endian) does not fit in message "
                 "'M' of 1 bytes"},
        BadInput{"BO_ 1 M: 8 E\n SG_ A : 0|8@1+ (1,0) [0|0] \"\" E\n"
                 " SG_ B : 4|8@1+ (1,0) [0|0] \"\" E\n",
                 3, 2, "signal 'B' overlaps signal 'A' in message 'M'"},
        BadInput{"BO_ 1 M: 8 E\n SG_ A m1 : 0|8@1+ (1,0) [0|0] \"\" E\n", 2, 2,
                 "is multiplexed (m1) but the message has no multiplexor (M)"},
        BadInput{"BO_ 1 M: 8 E\n SG_ A : 0|0@1+ (1,0) [0|0] \"\" E\n", 2, 2,
                 "has length 0, expected 1..64"},
        BadInput{"BO_ 1 M: 8 E\n SG_ A : 0|16@1+ (1,0) [0|0] \"\" E\nSIG_VALTYPE_ 1 A : 1;\n", 2, 2,
                 "is float (needs 32 bits) but has 16 bits"},
        BadInput{"BO_ 1 M: 65 E\n", 1, 1, "has length 65, more than 64 bytes"},
        BadInput{"BO_ 1 M: 8 E\nBO_ 1 N: 8 E\n", 2, 1, "duplicate message id 1"},
        BadInput{"BO_ 1 M: 8 E\n SG_ A : 0|8@1+ (1,0) [0|0] \"\" E\n"
                 " SG_ A : 8|8@1+ (1,0) [0|0] \"\" E\n",
                 3, 2, "duplicate signal 'A'"}),
    [](const auto& param_info) { return "case" + std::to_string(param_info.index); });

TEST(DbcParser, NonStrictKeepsEverythingElse) {
  const char* text =
      "BO_ 1 M: 8 E\n"
      " SG_ A : 0|8@1+ (1,0) [0|0] \"\" E\n"
      " SG_ B : 4|8@1+ (1,0) [0|0] \"\" E\n"     // overlaps A: warning only
      "BO_ oops\n"                               // broken statement: skipped
      " SG_ Lost : 0|8@1+ (1,0) [0|0] \"\" E\n"  // belonged to the broken message
      "BO_ 2 N: 8 E\n"
      " SG_ C : 0|8@1+ (1,0) [0|0] \"\" E\n"
      "CM_ SG_ 2 C \"kept\";\n";
  EXPECT_FALSE(parse_string(text).ok());
  ParseOptions options;
  options.strict = false;
  const ParseResult r = parse_string(text, options);
  ASSERT_TRUE(r.ok()) << r.error_message();
  EXPECT_GE(r.warnings.size(), 2U);
  ASSERT_EQ(r.value().messages.size(), 2U);
  EXPECT_EQ(r.value().messages[0].signals.size(), 2U);
  EXPECT_EQ(r.value().messages[1].signals.size(), 1U);
  EXPECT_EQ(r.value().messages[1].signals[0].comment, "kept");
}

TEST(DbcParser, ExtendedMultiplexingWithRangesAndCascade) {
  const char* text =
      "BO_ 2147483649 M: 8 E\n"
      " SG_ MUX M : 0|8@1+ (1,0) [0|0] \"\" E\n"
      " SG_ SUB m1M : 8|8@1+ (1,0) [0|0] \"\" E\n"
      " SG_ X m0 : 16|8@1+ (1,0) [0|0] \"\" E\n"
      " SG_ Y m2 : 16|16@1+ (1,0) [0|0] \"\" E\n"
      "SG_MUL_VAL_ 2147483649 SUB MUX 1-1;\n"
      "SG_MUL_VAL_ 2147483649 X MUX 0-0, 3-5;\n"
      "SG_MUL_VAL_ 2147483649 Y SUB 2-9;\n";
  const ParseResult r = parse_string(text);
  ASSERT_TRUE(r.ok()) << r.error_message();
  const Message& m = r.value().messages[0];
  ASSERT_TRUE(m.signals[2].mux.has_value());
  EXPECT_TRUE(m.signals[2].mux->extended);
  ASSERT_EQ(m.signals[2].mux->ranges.size(), 2U);
  EXPECT_EQ(m.signals[2].mux->ranges[1].low, 3U);
  EXPECT_EQ(m.signals[2].mux->ranges[1].high, 5U);
  EXPECT_EQ(m.signals[3].mux->multiplexor, "SUB");
  const ParseResult again = parse_string(write_string(r.value()));
  ASSERT_TRUE(again.ok()) << again.error_message();
  EXPECT_TRUE(again.value() == r.value());
}

TEST(DbcParser, Cp1252IsConvertedAndInvalidUtf8IsReportedWhenAsked) {
  const std::string text = "BU_: E\nCM_ BU_ E \"caf\xE9 \x80\";\n";
  const ParseResult r = parse_string(text);
  ASSERT_TRUE(r.ok()) << r.error_message();
  EXPECT_EQ(r.value().nodes[0].comment, "caf\xC3\xA9 \xE2\x82\xAC");
  ParseOptions utf8;
  utf8.encoding = TextEncoding::kUtf8;
  const ParseResult strict = parse_string(text, utf8);
  ASSERT_FALSE(strict.ok());
  EXPECT_EQ(strict.errors[0].line, 2U);
  EXPECT_EQ(strict.errors[0].column, 15U);
}

TEST(DbcParser, MissingFileIsAnErrorNotACrash) {
  const ParseResult r = parse_file("/nonexistent/zeus.dbc");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error_message().find("/nonexistent/zeus.dbc"), std::string::npos);
}

TEST(DbcParser, TruncatedInputsNeverCrash) {
  const std::string text = kFull;
  for (std::size_t n = 0; n < text.size(); n += 7) {
    ParseOptions options;
    options.strict = (n % 2) == 0;
    const ParseResult r = parse_string(std::string_view(text).substr(0, n), options);
    EXPECT_TRUE(r.ok() || !r.errors.empty()) << "prefix of " << n << " bytes";
  }
}

std::string colliding_signals(std::size_t count) {
  std::string text = "BO_ 1 M: 8 E\n";
  for (std::size_t i = 0; i < count; ++i) {
    text +=
        " SG_ S" + std::to_string(i) + " : " + std::to_string(i % 4) + "|1@1+ (1,0) [0|1] \"\" E\n";
  }
  return text;
}

// Thousands of one-bit signals on the same bits: a few reports, not one per pair, and the work
// stays linear (20000 signals used to take gigabytes of diagnostics).
TEST(DbcParser, OverlapReportsAreCappedPerMessage) {
  for (const std::size_t count : {4000U, 20000U}) {
    const auto start = std::chrono::steady_clock::now();
    const ParseResult strict = parse_string(colliding_signals(count));
    ASSERT_FALSE(strict.ok());
    EXPECT_LE(strict.errors.size(), 11U) << count;
    EXPECT_NE(strict.errors.back().message.find("more overlapping signals"), std::string::npos)
        << strict.errors.back().to_string();
    ParseOptions lenient;
    lenient.strict = false;
    const ParseResult loose = parse_string(colliding_signals(count), lenient);
    ASSERT_TRUE(loose.ok());
    EXPECT_EQ(loose.value().messages[0].signals.size(), count);
    EXPECT_LE(loose.warnings.size(), 11U) << count;
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20)) << count;
  }
}

TEST(DbcParser, MutuallyExclusiveMultiplexedSignalsOnTheSameBitsDoNotOverlap) {
  std::string text = "BO_ 1 M: 8 E\n SG_ Mux M : 0|8@1+ (1,0) [0|0] \"\" E\n";
  for (int v = 0; v < 256; ++v) {
    text +=
        " SG_ S" + std::to_string(v) + " m" + std::to_string(v) + " : 8|16@1+ (1,0) [0|0] \"\" E\n";
  }
  text += " SG_ Plain : 20|4@1+ (1,0) [0|0] \"\" E\n";  // under every Sn
  const ParseResult r = parse_string(text);
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.errors.size(), 11U);
  EXPECT_EQ(r.errors[0].message, "signal 'Plain' overlaps signal 'S0' in message 'M'");
  text.erase(text.rfind(" SG_ Plain"));
  EXPECT_TRUE(parse_string(text).ok());
}

TEST(DbcParser, DirectoriesAndUnreadableFilesAreErrorsWithTheReason) {
  const ParseResult dir = parse_file(::testing::TempDir());
  ASSERT_FALSE(dir.ok());
  EXPECT_NE(dir.error_message().find("Is a directory"), std::string::npos) << dir.error_message();
  EXPECT_EQ(dir.error_message().find(":0:0"), std::string::npos) << dir.error_message();
  const ParseResult mem = parse_file("/proc/self/mem");
  ASSERT_FALSE(mem.ok());
  EXPECT_NE(mem.error_message().find("Input/output error"), std::string::npos)
      << mem.error_message();
  const ParseResult missing = parse_file("/nonexistent/zeus.dbc");
  EXPECT_EQ(missing.error_message(),
            "/nonexistent/zeus.dbc: cannot open: No such file or directory");
}

TEST(DbcParser, AnEmptyFileIsAnErrorInStrictMode) {
  const ParseResult strict = parse_string(" \n\r\n\t");
  ASSERT_FALSE(strict.ok());
  EXPECT_EQ(strict.error_message(), "<string>: empty DBC file (no statements)");
  EXPECT_FALSE(parse_string("\xEF\xBB\xBF\n").ok());
  ParseOptions lenient;
  lenient.strict = false;
  EXPECT_TRUE(parse_string("", lenient).ok());
}

TEST(DbcParser, IdsBeyond29BitsWithoutTheExtendedFlagAreErrorsNamingTheLine) {
  // 0x20000000 and up: no CAN frame carries it, with or without bit 31 read as a flag.
  const ParseResult r = parse_string("VERSION \"\"\nBO_ 536870912 M: 8 E\n");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors[0].line, 2U);
  EXPECT_NE(r.errors[0].message.find("536870912 does not fit 29 bits"), std::string::npos)
      << r.error_message();
  // The largest 29-bit id with and without bit 31, and CANdb++'s holder of loose signals.
  EXPECT_TRUE(parse_string("BO_ 2684354559 M: 8 E\n").ok());
  EXPECT_TRUE(parse_string("BO_ 536870911 M: 8 E\n").ok());
  EXPECT_TRUE(parse_string("BO_ 3221225472 VECTOR__INDEPENDENT_SIG_MSG: 0 Vector__XXX\n").ok());
}

TEST(DbcParser, ABareMultiplexerIndicatorIsAPlainSignalWhenNotStrict) {
  const char* text =
      "BO_ 1 M: 8 E\n SG_ A m : 0|8@1+ (1,0) [0|0] \"\" E\n SG_ B : 8|8@1+ (1,0) [0|0] \"\" E\n";
  EXPECT_FALSE(parse_string(text).ok());
  ParseOptions lenient;
  lenient.strict = false;
  const ParseResult r = parse_string(text, lenient);
  ASSERT_TRUE(r.ok()) << r.error_message();
  const Message& m = r.value().messages[0];
  ASSERT_EQ(m.signals.size(), 2U);
  EXPECT_EQ(m.signals[0].name, "A");
  EXPECT_FALSE(m.signals[0].mux.has_value());
  EXPECT_FALSE(m.signals[0].is_multiplexor);
  ASSERT_EQ(r.warnings.size(), 1U);
  EXPECT_EQ(r.warnings[0].line, 2U);
}

}  // namespace
}  // namespace zeus::dbc
