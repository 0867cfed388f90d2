// zeus-envelope-check: checks every command frame of candump -L recordings against a vehicle
// profile's envelope with its own DBC reader, bit extraction and CRC (tests/envelope/README.md).
// Exit status: 0 clean, 1 a violation, 2 bad input (the message names file:line).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "zeus/envelope/checker.hpp"
#include "zeus/envelope/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Checks the command frames of bus recordings against a profile's envelope",
               "zeus-envelope-check"};
  std::string profile, dbc;
  std::vector<std::string> recordings;
  zeus::envelope::CheckOptions options;
  std::size_t max_printed = 100;
  app.add_option("--profile", profile, "vehicle profile YAML (limits, command/report messages)")
      ->required();
  app.add_option("--dbc", dbc, "DBC file (default: the profile's dbc: key)");
  app.add_option("--control-period-ms", options.control_period_ms,
                 "zeusd's control period (control.rate_hz); a step's dt is at most this")
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--stamp-slack-ms", options.stamp_slack_ms,
                 "how much later than its step a frame may be stamped (default: one period)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--interval-jitter-ms", options.interval_jitter_ms,
                 "slack on the minimum interval between two frames of a message")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--window-ms", options.window_ms, "longest span over which rates are checked")
      ->check(CLI::Range(1.0, 60000.0));
  app.add_flag("--foreign-is-violation", options.foreign_is_violation,
               "a command id received from another sender (marked R) is a violation");
  app.add_option("--max-printed", max_printed, "print at most this many violations per file");
  app.add_option("recordings", recordings, "candump -L recordings (zeusd --record)")
      ->required()
      ->check(CLI::ExistingFile);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    const auto checker = zeus::envelope::make_checker(profile, dbc, options);
    bool clean = true;
    for (const auto& path : recordings) {
      const auto summary = checker.check(zeus::envelope::read_recording(path));
      std::size_t printed = 0;
      for (const auto& v : summary.violations) {
        if (printed++ < max_printed) fmt::print("{}\n", zeus::envelope::to_string(v));
      }
      fmt::print(
          "{}: {} frames, {} command frames checked, {} foreign, {} reports: {} "
          "violation{}\n",
          path, summary.frames, summary.command_frames, summary.foreign_frames,
          summary.report_frames, summary.violations.size(),
          summary.violations.size() == 1 ? "" : "s");
      clean = clean && summary.violations.empty();
    }
    return clean ? 0 : 1;
  } catch (const zeus::envelope::InputError& e) {
    fmt::print(stderr, "zeus-envelope-check: {}\n", e.what());
    return 2;
  }
}
