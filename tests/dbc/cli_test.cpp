// zeus-dbc as a real process: decode/encode/dump/convert output and exit codes.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "corpus_path.hpp"

namespace {

struct Process {
  int status = -1;
  std::string out;
};

// Runs a shell command line, capturing stdout (stderr merged when asked).
Process run(const std::string& command) {
  Process r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf;
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string tool() {
  return std::string(ZEUS_BINARY_DIR) + "/bin/zeus-dbc";
}
std::string dbw() {
  return std::string(ZEUS_SOURCE_DIR) + "/dbc/zeus_dbw.dbc";
}

TEST(ZeusDbcCli, DecodeMotohawkLikeCantools) {
  const auto moto = zeus::dbc::test::corpus_dir("cantools") / "motohawk.dbc";
  ZEUS_REQUIRE_CORPUS(moto.parent_path());
  const Process r =
      run("printf '(1579857014.345944) can0 1F0#804A0F0000000000\\n"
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
  const Process single = run("echo '(1.0) can0 1F0#804A0F0000000000' | " + tool() +
                             " decode --single-line " + moto.string());
  EXPECT_EQ(single.out,
            "(0000000001.000000) can0 1F0#804A0F0000000000 :: ExampleMessage(Temperature: "
            "255.92 degK, AverageRadius: 0.0 m, Enable: 'Enabled' -)\n");
}

TEST(ZeusDbcCli, EncodePrintsCansendSyntaxAndRangeErrors) {
  const Process plain = run(tool() + " encode " + dbw() + " DBW_EnableCmd EnableRequest=1");
  EXPECT_EQ(plain.status, 0) << plain.out;
  EXPECT_EQ(plain.out, "060#0100000000000000\n");
  // With the hooks: counter 3 in byte 6 low nibble, CRC-8 J1850 of bytes 0..6 in byte 7.
  const Process hooked = run(tool() + " encode " + dbw() +
                             " DBW_EnableCmd EnableRequest=1 --counter 3"
                             " --integrity crc8_j1850:Checksum:Counter");
  EXPECT_EQ(hooked.status, 0) << hooked.out;
  ASSERT_EQ(hooked.out.size(), plain.out.size()) << hooked.out;
  EXPECT_TRUE(hooked.out.starts_with("060#01000000000003")) << hooked.out;
  EXPECT_NE(hooked.out.substr(18, 2), "00") << hooked.out;
  const Process wrong =
      run(tool() + " encode " + dbw() + " DBW_EnableCmd --integrity crc9:Checksum 2>&1");
  EXPECT_EQ(wrong.status, 1);
  EXPECT_NE(wrong.out.find("unknown checksum scheme 'crc9'"), std::string::npos) << wrong.out;
  const Process bad = run(tool() + " encode " + dbw() + " DBW_SteeringCmd SteerAngleCmd=3 2>&1");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.out.find("signal 'SteerAngleCmd': value 3 outside range [-1, 1]"),
            std::string::npos)
      << bad.out;
  const Process unknown = run(tool() + " encode " + dbw() + " NoSuchMessage 2>&1");
  EXPECT_EQ(unknown.status, 1);
  EXPECT_NE(unknown.out.find("no message named or with id 'NoSuchMessage'"), std::string::npos);
}

TEST(ZeusDbcCli, EncodeThenDecodeRoundTrip) {
  const Process enc = run(tool() + " encode " + dbw() + " DBW_SteeringCmd SteerAngleCmd=-0.25 " +
                          "SteerRateLimit=1.5 SteerCmdActive=1");
  ASSERT_EQ(enc.status, 0) << enc.out;
  const Process dec = run("echo '" + enc.out.substr(0, enc.out.size() - 1) + "' | " + tool() +
                          " decode --single-line " + dbw());
  EXPECT_NE(dec.out.find("SteerAngleCmd: -0.25 rad"), std::string::npos) << dec.out;
  EXPECT_NE(dec.out.find("SteerRateLimit: 1.5 rad/s"), std::string::npos) << dec.out;
}

TEST(ZeusDbcCli, DumpAndJson) {
  const Process dump = run(tool() + " dump " + dbw());
  EXPECT_EQ(dump.status, 0);
  EXPECT_NE(dump.out.find("DBW_SteeringCmd"), std::string::npos);
  EXPECT_NE(dump.out.find("cycle time:"), std::string::npos);
  const Process json = run(tool() + " convert --json " + dbw());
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
  const Process r = run(tool() + " dump " + bad + " 2>&1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find(bad + ":2:9: expected ':', found '8'"), std::string::npos) << r.out;
  const Process line = run("echo '(1.0) can0 1F0#0' | " + tool() + " decode " + dbw() + " 2>&1");
  EXPECT_EQ(line.status, 1);
  EXPECT_NE(line.out.find("<stdin>:1:16: expected two hex digits per data byte"), std::string::npos)
      << line.out;
}

TEST(ZeusDbcCli, DirectoriesAndUnreadableLogsAreErrorsWithTheReason) {
  const std::string dir = ::testing::TempDir();
  const Process dbc = run(tool() + " dump " + dir + " 2>&1");
  EXPECT_EQ(dbc.status, 1);
  EXPECT_NE(dbc.out.find("Is a directory"), std::string::npos) << dbc.out;
  const Process log = run(tool() + " decode " + dbw() + " " + dir + " 2>&1");
  EXPECT_EQ(log.status, 1);
  EXPECT_NE(log.out.find(dir + ": Is a directory"), std::string::npos) << log.out;
  const Process mem = run(tool() + " decode " + dbw() + " /proc/self/mem 2>&1");
  EXPECT_EQ(mem.status, 1);
  EXPECT_NE(mem.out.find("/proc/self/mem: read error: Input/output error"), std::string::npos)
      << mem.out;
}

}  // namespace
