// zeus-gnss as a real process: exit codes, errors with their reason, TPV JSON of an NMEA log
// (the slower RMC's speed included) and OEM7 -> NMEA.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "zeus/gnss/framer.hpp"
#include "zeus/gnss/nmea.hpp"
#include "zeus/gnss/oem7.hpp"
#include "zeus/testing/command.hpp"

namespace zeus::gnss {
namespace {

using Process = zeus::testing::CommandResult;
using zeus::testing::run_command;

std::string tool() {
  return std::string(ZEUS_BINARY_DIR) + "/bin/zeus-gnss";
}

std::string sentence(const std::string& body) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "*%02X\r\n", nmea_checksum(body));
  return "$" + body + buf;
}

TEST(ZeusGnssCli, HelpVersionAndUsageErrors) {
  const Process help = run_command(tool() + " decode --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("Examples:"), std::string::npos) << help.out;
  const Process version = run_command(tool() + " --version");
  EXPECT_EQ(version.status, 0);
  EXPECT_TRUE(version.out.starts_with("zeus-gnss ")) << version.out;
  EXPECT_EQ(run_command(tool() + " decode x.log --frobnicate 2>/dev/null").status, 2);
  EXPECT_EQ(run_command(tool() + " decode x.log --json --nmea 2>/dev/null").status, 2);
  EXPECT_EQ(run_command(tool() + " 2>/dev/null").status, 2);
}

TEST(ZeusGnssCli, UnreadableInputsAreDataErrorsWithTheReason) {
  const Process dir = run_command(tool() + " decode " + ::testing::TempDir() + " 2>&1");
  EXPECT_EQ(dir.status, 1);
  EXPECT_NE(dir.out.find("Is a directory"), std::string::npos) << dir.out;
  const Process missing = run_command(tool() + " decode /nonexistent/x.log 2>&1");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.out.find("No such file or directory"), std::string::npos) << missing.out;
  const Process mem = run_command(tool() + " decode /proc/self/mem 2>&1");
  EXPECT_EQ(mem.status, 1);
  EXPECT_NE(mem.out.find("Input/output error"), std::string::npos) << mem.out;
}

TEST(ZeusGnssCli, OneTpvPerEpochWithTheSlowerRmcsSpeed) {
  const std::string path = ::testing::TempDir() + "/zeus_gnss_cli.nmea";
  {
    std::ofstream out(path, std::ios::binary);
    out << sentence("GPRMC,123519.00,A,4807.038,N,01131.000,E,022.4,084.4,230394,,,A");
    for (int i = 0; i < 3; ++i) {
      const std::string t = "1235" + std::to_string(19 + i) + ".00";
      out << sentence("GPGGA," + t + ",4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,");
      if (i == 2)
        out << sentence("GPRMC," + t + ",A,4807.038,N,01131.000,E,010.0,090.0,230394,,,A");
    }
  }
  const Process r = run_command(tool() + " decode " + path + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  std::istringstream lines(r.out);
  std::vector<nlohmann::json> tpv;
  for (std::string line; std::getline(lines, line);) tpv.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(tpv.size(), 3U) << r.out;
  EXPECT_EQ(tpv[0]["time"], "1994-03-23T12:35:19.000Z");
  EXPECT_EQ(tpv[0]["mode"], 3);
  EXPECT_NEAR(tpv[0]["lat"].get<double>(), 48.1173, 1e-9);
  EXPECT_NEAR(tpv[0]["altMSL"].get<double>(), 545.4, 1e-9);
  EXPECT_NEAR(tpv[0]["altHAE"].get<double>(), 545.4 + 46.9, 1e-9);
  EXPECT_FALSE(tpv[1].contains("speed"));
  EXPECT_NEAR(tpv[2]["speed"].get<double>(), 10.0 * 1852.0 / 3600.0, 1e-9);  // last epoch too
  EXPECT_NEAR(tpv[2]["track"].get<double>(), 90.0, 1e-9);
}

TEST(ZeusGnssCli, Oem7BecomesNmea) {
  const auto log =
      std::filesystem::path(ZEUS_SHARED_DATA) / "gnss/oem7/novatel_oem7_driver_bestpos.gps";
  if (!std::filesystem::exists(log)) GTEST_SKIP() << log << " is absent";
  const Process r = run_command(tool() + " decode --nmea " + log.string());
  EXPECT_EQ(r.status, 0) << r.out;
  std::istringstream lines(r.out);
  int gga = 0;
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto d = nmea::decode(line);
    ASSERT_EQ(d.status, nmea::DecodeStatus::kDecoded) << line << ": " << d.error.message;
    if (std::holds_alternative<nmea::Gga>(d.sentence.body)) ++gga;
  }
  EXPECT_GT(gga, 0) << r.out;
}

}  // namespace
}  // namespace zeus::gnss
