// zeus-dbc as a real process: decode/encode/dump/convert output and exit codes.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "corpus_path.hpp"
#include "zeus/testing/command.hpp"

namespace {

using Process = zeus::testing::CommandResult;
using zeus::testing::run_command;

std::string tool() {
  return std::string(ZEUS_BINARY_DIR) + "/bin/zeus-dbc";
}
std::string dbw() {
  return std::string(ZEUS_SOURCE_DIR) + "/dbc/zeus_dbw.dbc";
}

TEST(ZeusDbcCli, DecodeMotohawkLikeCantools) {
  const auto moto = zeus::dbc::test::corpus_dir("cantools") / "motohawk.dbc";
  ZEUS_REQUIRE_CORPUS(moto.parent_path());
  const Process r = run_command(
      "printf '(1579857014.345944) can0 1F0#804A0F0000000000\\n"
      "  vcan0  1F0   [8]  80 4A 0F 00 00 00 00 00\\n"
      "  vcan0  7FF   [1]  01\\n' | " +
      tool() + " decode " + moto.string() + " -");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out,
            "(1579857014.345944) can0 1F0#804A0F0000000000 ::\n"
            "ExampleMessage(\n"
            "    Temperature: 255.92 degK,\n"
            "    AverageRadius: 0.0 m,\n"
            "    Enable: 'Enabled' -\n"
            ")\n"
            "  vcan0  1F0   [8]  80 4A 0F 00 00 00 00 00 ::\n"
            "ExampleMessage(\n"
            "    Temperature: 255.92 degK,\n"
            "    AverageRadius: 0.0 m,\n"
            "    Enable: 'Enabled' -\n"
            ")\n"
            "  vcan0  7FF   [1]  01\n");
  const Process single = run_command("echo '(1.0) can0 1F0#804A0F0000000000' | " + tool() +
                                     " decode --single-line " + moto.string());
  EXPECT_EQ(single.out,
            "(0000000001.000000) can0 1F0#804A0F0000000000 :: ExampleMessage(Temperature: "
            "255.92 degK, AverageRadius: 0.0 m, Enable: 'Enabled' -)\n");
}

TEST(ZeusDbcCli, EncodePrintsCansendSyntaxAndRangeErrors) {
  const Process plain = run_command(tool() + " encode " + dbw() + " DBW_EnableCmd EnableRequest=1");
  EXPECT_EQ(plain.status, 0) << plain.out;
  EXPECT_EQ(plain.out, "060#0100000000000000\n");
  // With the hooks: counter 3 in byte 6 low nibble, CRC-8 J1850 of bytes 0..6 in byte 7.
  const Process hooked = run_command(tool() + " encode " + dbw() +
                                     " DBW_EnableCmd EnableRequest=1 --counter 3"
                                     " --integrity crc8_j1850:Checksum:Counter");
  EXPECT_EQ(hooked.status, 0) << hooked.out;
  ASSERT_EQ(hooked.out.size(), plain.out.size()) << hooked.out;
  EXPECT_TRUE(hooked.out.starts_with("060#01000000000003")) << hooked.out;
  EXPECT_NE(hooked.out.substr(18, 2), "00") << hooked.out;
  const Process wrong =
      run_command(tool() + " encode " + dbw() + " DBW_EnableCmd --integrity crc9:Checksum 2>&1");
  EXPECT_EQ(wrong.status, 1);
  EXPECT_NE(wrong.out.find("unknown checksum scheme 'crc9'"), std::string::npos) << wrong.out;
  const Process bad =
      run_command(tool() + " encode " + dbw() + " DBW_SteeringCmd SteerAngleCmd=3 2>&1");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.out.find("signal 'SteerAngleCmd': value 3 outside range [-1, 1]"),
            std::string::npos)
      << bad.out;
  const Process unknown = run_command(tool() + " encode " + dbw() + " NoSuchMessage 2>&1");
  EXPECT_EQ(unknown.status, 1);
  EXPECT_NE(unknown.out.find("no message named or with id 'NoSuchMessage'"), std::string::npos);
}

TEST(ZeusDbcCli, EncodeThenDecodeRoundTrip) {
  const Process enc =
      run_command(tool() + " encode " + dbw() + " DBW_SteeringCmd SteerAngleCmd=-0.25 " +
                  "SteerRateLimit=1.5 SteerCmdActive=1");
  ASSERT_EQ(enc.status, 0) << enc.out;
  const Process dec = run_command("echo '" + enc.out.substr(0, enc.out.size() - 1) + "' | " +
                                  tool() + " decode --single-line " + dbw());
  EXPECT_NE(dec.out.find("SteerAngleCmd: -0.25 rad"), std::string::npos) << dec.out;
  EXPECT_NE(dec.out.find("SteerRateLimit: 1.5 rad/s"), std::string::npos) << dec.out;
}

TEST(ZeusDbcCli, DumpAndJson) {
  const Process dump = run_command(tool() + " dump " + dbw());
  EXPECT_EQ(dump.status, 0);
  EXPECT_NE(dump.out.find("DBW_SteeringCmd"), std::string::npos);
  EXPECT_NE(dump.out.find("cycle time:"), std::string::npos);
  const Process json = run_command(tool() + " convert --json " + dbw());
  ASSERT_EQ(json.status, 0);
  const auto j = nlohmann::json::parse(json.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded());
  ASSERT_TRUE(j["messages"].is_array());
  EXPECT_GE(j["messages"].size(), 5U);
  EXPECT_EQ(j["messages"][0]["name"], "DBW_EnableCmd");
}

TEST(ZeusDbcCli, BadFilesAndLinesAreReportedWithPlaces) {
  const std::string dir = ::testing::TempDir();
  const std::string bad = dir + "/zeus_dbc_cli_bad.dbc";
  std::ofstream(bad) << "VERSION \"\"\nBO_ 1 M 8 E\n";
  const Process r = run_command(tool() + " dump " + bad + " 2>&1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find(bad + ":2:9: expected ':', found '8'"), std::string::npos) << r.out;
  const Process line =
      run_command("echo '(1.0) can0 1F0#0' | " + tool() + " decode " + dbw() + " 2>&1");
  EXPECT_EQ(line.status, 1);
  EXPECT_NE(line.out.find("<stdin>:1:16: expected two hex digits per data byte"), std::string::npos)
      << line.out;
}

TEST(ZeusDbcCli, DirectoriesAndUnreadableLogsAreErrorsWithTheReason) {
  const std::string dir = ::testing::TempDir();
  const Process dbc = run_command(tool() + " dump " + dir + " 2>&1");
  EXPECT_EQ(dbc.status, 1);
  EXPECT_NE(dbc.out.find("Is a directory"), std::string::npos) << dbc.out;
  const Process log = run_command(tool() + " decode " + dbw() + " " + dir + " 2>&1");
  EXPECT_EQ(log.status, 1);
  EXPECT_NE(log.out.find(dir + ": Is a directory"), std::string::npos) << log.out;
  const Process mem = run_command(tool() + " decode " + dbw() + " /proc/self/mem 2>&1");
  EXPECT_EQ(mem.status, 1);
  EXPECT_NE(mem.out.find("/proc/self/mem: read error: Input/output error"), std::string::npos)
      << mem.out;
}

// A DBC with a label holding quotes, prunable labels, an overlap (strict fails) and long names.
std::string cantools_style_dbc() {
  const std::string path = ::testing::TempDir() + "/zeus_dbc_cli_cantools.dbc";
  std::ofstream(path)
      << "VERSION \"\"\n"
         "BO_ 291 Status: 2 E\n"
         " SG_ Mode : 0|4@1+ (1,0) [0|15] \"\" E\n"
         " SG_ Door : 4|4@1+ (1,0) [0|15] \"\" E\n"
         " SG_ Clash : 3|2@1+ (1,0) [0|3] \"\" E\n"
         " SG_ Gear_Short : 8|8@1+ (1,0) [0|255] \"\" E\n"
         "BA_DEF_ SG_ \"SystemSignalLongSymbol\" STRING ;\n"
         "BA_DEF_ BO_ \"SystemMessageLongSymbol\" STRING ;\n"
         "BA_ \"SystemMessageLongSymbol\" BO_ 291 \"Status_With_A_Long_Name\";\n"
         "BA_ \"SystemSignalLongSymbol\" SG_ 291 Gear_Short \"Gear_Long_Name\";\n"
         "VAL_ 291 Mode 1 \"it's on\" 2 \"say \\\"hi\\\"\" 3 \"both ' and \\\"\" ;\n"
         "VAL_ 291 Door 0 \"Door_State_Closed\" 1 \"Door_State_Open\" ;\n";
  return path;
}

TEST(ZeusDbcCli, DecodeTakesCantoolsOptions) {
  const std::string dbc = cantools_style_dbc();
  const std::string frames =
      "printf '(1.5) can0 123#1107\\n(1.5) can0 123#1207\\n(1.5) can0 123#1307\\n' | ";
  // Strict loading fails on the overlap; --no-strict is taken before and after the subcommand.
  EXPECT_EQ(run_command(frames + tool() + " decode " + dbc + " 2>/dev/null").status, 1);
  const Process after =
      run_command(frames + tool() + " decode -s " + dbc + " --no-strict 2>/dev/null");
  const Process before =
      run_command(frames + tool() + " --no-strict decode -s " + dbc + " 2>/dev/null");
  EXPECT_EQ(after.status, 0);
  EXPECT_EQ(after.out, before.out);
  // Labels read back as Python string literals; long names replace the 32-character ones.
  EXPECT_EQ(after.out,
            "(0000000001.500000) can0 123#1107 :: Status_With_A_Long_Name(Mode: \"it's on\", "
            "Door: 'Door_State_Open', Clash: 2, Gear_Long_Name: 7)\n"
            "(0000000001.500000) can0 123#1207 :: Status_With_A_Long_Name(Mode: 'say \"hi\"', "
            "Door: 'Door_State_Open', Clash: 2, Gear_Long_Name: 7)\n"
            "(0000000001.500000) can0 123#1307 :: Status_With_A_Long_Name(Mode: 'both \\' and "
            "\"', Door: 'Door_State_Open', Clash: 2, Gear_Long_Name: 7)\n");
  const Process raw = run_command(
      frames + tool() + " decode --no-strict -s -c --prune --verbatim " + dbc + " 2>/dev/null");
  EXPECT_EQ(raw.status, 0);
  EXPECT_NE(raw.out.find("(1.5) can0 123#1107 :: Status_With_A_Long_Name(Mode: 1, Door: 1,"),
            std::string::npos)
      << raw.out;
  const Process pruned = run_command(
      frames + tool() + " decode --no-strict --single-line --prune " + dbc + " 2>/dev/null");
  EXPECT_NE(pruned.out.find("Door: 'Open'"), std::string::npos) << pruned.out;
  // Frame id mask: 0x12F matches message 0x123 when only the high bits are compared.
  const Process masked = run_command("echo '(1.0) can0 12F#1107' | " + tool() +
                                     " decode --no-strict -s -m 0x7F0 " + dbc + " 2>/dev/null");
  EXPECT_NE(masked.out.find(":: Status_With_A_Long_Name("), std::string::npos) << masked.out;
  const Process unmasked = run_command("echo '(1.0) can0 12F#1107' | " + tool() +
                                       " decode --no-strict -s " + dbc + " 2>/dev/null");
  EXPECT_EQ(unmasked.out, "(0000000001.000000) can0 12F#1107\n");
}

TEST(ZeusDbcCli, EverySubcommandTakesNoStrictOnEitherSide) {
  const std::string dbc = cantools_style_dbc();
  for (const std::string sub : {"dump", "convert", "encode"}) {
    const std::string args = sub == "encode" ? " Status Mode=1" : "";
    EXPECT_EQ(run_command(tool() + " " + sub + " " + dbc + args + " >/dev/null 2>&1").status, 1)
        << sub;
    EXPECT_EQ(
        run_command(tool() + " --no-strict " + sub + " " + dbc + args + " >/dev/null 2>&1").status,
        0)
        << sub;
    EXPECT_EQ(
        run_command(tool() + " " + sub + " " + dbc + args + " --no-strict >/dev/null 2>&1").status,
        0)
        << sub;
  }
  const Process encoded = run_command(tool() + " encode --no-strict " + dbc +
                                      " Status_With_A_Long_Name Gear_Long_Name=9");
  EXPECT_EQ(encoded.out, "123#0009\n");
}

TEST(ZeusDbcCli, HelpVersionAndUsageErrors) {
  const Process help = run_command(tool() + " --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("Examples:"), std::string::npos);
  const Process version = run_command(tool() + " --version");
  EXPECT_EQ(version.status, 0);
  EXPECT_TRUE(version.out.starts_with("zeus-dbc ")) << version.out;
  EXPECT_EQ(
      run_command(tool() + " decode --frobnicate " + dbw() + " </dev/null 2>/dev/null").status, 2);
  EXPECT_EQ(run_command(tool() + " 2>/dev/null").status, 2);
  EXPECT_EQ(run_command(tool() + " decode 2>/dev/null").status, 2);
}

}  // namespace
