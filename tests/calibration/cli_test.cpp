// zeus-calib as a real process: an unknown option is named as the error (exit 2) for the
// program and every subcommand, before any missing argument and before anything runs; bad
// input files are data errors (exit 1) naming the place.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "zeus/testing/command.hpp"

namespace {

using Process = zeus::testing::CommandResult;

Process run(const std::string& arguments) {
  return zeus::testing::run_command(std::string(ZEUS_BINARY_DIR) + "/bin/zeus-calib " + arguments +
                                    " 2>&1");
}

TEST(ZeusCalibCli, AnUnknownOptionIsNamedForTheProgramAndEverySubcommand) {
  for (const std::string prefix :
       {"", "intrinsics", "extrinsics", "check", "convert", "convert x.yaml --to yaml",
        "extrinsics /nonexistent --camera c.yaml --inner 7x5 --square 0.1"}) {
    const Process p = run(prefix + " --bogus");
    EXPECT_EQ(p.status, 2) << prefix << ": " << p.out;
    EXPECT_NE(p.out.find("unknown option --bogus"), std::string::npos) << prefix << ": " << p.out;
    EXPECT_EQ(p.out.find("Example"), std::string::npos) << "the help text, not an error: " << p.out;
  }
  // A value that looks like an option is the option's value, not an unknown option.
  const Process offset =
      run("extrinsics /nonexistent --camera /nonexistent/c.yaml --inner 7x5 --square 0.1 "
          "--pattern-offset -0.01x0");
  EXPECT_EQ(offset.out.find("unknown option"), std::string::npos) << offset.out;
  EXPECT_EQ(run("intrinsics --bogus=3").status, 2);
}

TEST(ZeusCalibCli, HelpAndVersionStillWork) {
  EXPECT_EQ(run("--help").status, 0);
  EXPECT_EQ(run("extrinsics --help").status, 0);
  const Process version = run("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_NE(version.out.find("zeus-calib "), std::string::npos) << version.out;
  EXPECT_EQ(run("").status, 2);
}

TEST(ZeusCalibCli, BadInputIsADataErrorNamingThePlace) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "zeus_calib_cli";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "board.yaml") << "inner_corners: [7, 5]\nsquare_size_m: fast\n";
  const Process p = run("convert " + (dir / "board.yaml").string() + " --to kalibr");
  EXPECT_EQ(p.status, 1) << p.out;
  std::ofstream(dir / "camera.yaml") << "width: 10\nheight: 10\ndistortion_model: plumb_bob\n"
                                        "D: [0, 0, 0, 0, 0]\nK: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
                                        "focal: 3\n";
  const Process camera = run("convert " + (dir / "camera.yaml").string() + " --to kalibr");
  EXPECT_EQ(camera.status, 1) << camera.out;
  EXPECT_NE(camera.out.find("camera.yaml:6:1: focal: unknown key"), std::string::npos)
      << camera.out;
}

// An ACFR CSV converts to ACFR's own estimate, and the tool says how many rows that kept.
TEST(ZeusCalibCli, AnAcfrCsvConvertsToAcfrsEstimateAndSaysWhichRowsItKept) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "zeus_calib_cli_acfr";
  std::filesystem::create_directories(dir);
  std::ofstream csv(dir / "acfr.csv");
  csv << "roll,pitch,yaw,x,y,z\n";
  for (int i = 0; i < 9; ++i)
    csv << "-1.7,-0.02,-1.5,0.06," << 0.003 + 0.001 * (i - 4) << ",-0.19\n";
  csv << "-1.7,-0.02,-1.5,0.06,0.003,-0.40\n";  // 21 cm off in z: ACFR's assess step drops it
  csv.close();
  const Process p = run("convert " + (dir / "acfr.csv").string() + " --to acfr");
  EXPECT_EQ(p.status, 0) << p.out;
  EXPECT_NE(p.out.find("ACFR's estimate from 9 of its 10 rows"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("-1.700000,-0.020000,-1.500000,0.060000,0.003000,-0.190000"),
            std::string::npos)
      << p.out;
}

}  // namespace
