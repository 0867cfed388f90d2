// zeus-envelope-check as a process: exit 0 clean, 1 on a violation (printed with file:line,
// frame, rule, value and bound), 2 on bad input naming file:line, or on an unknown flag.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "synth.hpp"

namespace zeus::envelope {
namespace {

const std::filesystem::path kProfile =
    std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/profiles/zeus_dbw.yaml";
const std::filesystem::path kCli =
    std::filesystem::path(ZEUS_BINARY_DIR) / "bin/zeus-envelope-check";

struct Run {
  int code = -1;
  std::string output;
};

Run run(const std::string& args) {
  Run r;
  FILE* pipe = ::popen((kCli.string() + " " + args + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) r.output += buffer.data();
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("zeus_envelope_cli_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    const auto checker = make_checker(kProfile);
    test::SyntheticBus bus(checker);
    for (int k = 0; k < 100; ++k) {
      const std::int64_t t = 1'797'202'445'000'000'000 + k * 10'000'000LL;
      bus.speed(t - 1'000'000, 3.0);
      bus.step(t, {});
    }
    write_recording(dir_ / "clean.log", bus.recording());
    auto& steering =
        bus.recording().frames[test::frames_of(checker, bus.recording(), "DBW_SteeringCmd")[10]];
    steering.data[7] ^= 0x10;  // its CRC
    fault_line_ = steering.line;
    write_recording(dir_ / "fault.log", bus.recording());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string profile() const { return "--profile " + kProfile.string() + " "; }
  std::filesystem::path dir_;
  int fault_line_ = 0;
};

TEST_F(Cli, CleanRecordingExitsZero) {
  const auto r = run(profile() + (dir_ / "clean.log").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("clean.log: 420 frames, 320 command frames checked, 0 foreign, 100 "
                          "reports: 0 violations"),
            std::string::npos)
      << r.output;
}

TEST_F(Cli, ViolationExitsOneAndNamesFileLineRuleValueAndBound) {
  const auto dbc = std::filesystem::path(ZEUS_SOURCE_DIR) / "dbc/zeus_dbw.dbc";
  const auto r = run(profile() + "--dbc " + dbc.string() + " " + (dir_ / "fault.log").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("fault.log:" + std::to_string(fault_line_) + ": checksum: "),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("crc8_j1850 over the other bytes gives 0x"), std::string::npos);
  EXPECT_NE(r.output.find(" bench 061#"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 violation\n"), std::string::npos) << r.output;
}

TEST_F(Cli, BadInputExitsTwoNamingThePlace) {
  std::ofstream(dir_ / "bad.log") << "(1.000000) bench 061#00 T\n(2.0) bench 061#0\n";
  auto r = run(profile() + (dir_ / "bad.log").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.log:2:17: expected two hex digits per data byte"), std::string::npos)
      << r.output;
  r = run("--profile /nonexistent.yaml " + (dir_ / "clean.log").string());
  EXPECT_EQ(r.code, 2) << r.output;
  r = run(profile() + "--dbc /nonexistent.dbc " + (dir_ / "clean.log").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent.dbc: cannot open the DBC file"), std::string::npos);
  r = run(profile() + "--no-such-flag " + (dir_ / "clean.log").string());
  EXPECT_EQ(r.code, 2) << r.output;
  r = run(profile() + (dir_ / "missing.log").string());
  EXPECT_EQ(r.code, 2) << r.output;
}

}  // namespace
}  // namespace zeus::envelope
