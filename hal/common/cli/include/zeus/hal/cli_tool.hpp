// What every zeus command-line tool (zeus-dbc, zeus-gnss, zeus-lidar, zeus-record) shares, so
// each says only what it does: --help with the tool's examples, --version, the exit statuses
// (0 ok, 1 data errors, 2 usage errors), Ctrl-C and SIGTERM as a request to stop the work, and
// a closed output pipe as a write error rather than a death by SIGPIPE.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <functional>
#include <optional>
#include <string>

namespace zeus::hal::cli {

inline constexpr int kOk = 0;
inline constexpr int kDataError = 1;
inline constexpr int kUsageError = 2;

// The examples (and exit statuses) as the help's footer, and --version printing
// "<name> <version>".
void describe(CLI::App& app, const std::string& name, const std::string& version,
              const std::string& examples);

// Parses the command line: nullopt to go on, else the status to exit with (0 after --help or
// --version, kUsageError after a usage error), CLI11 having printed what it had to.
std::optional<int> parse(CLI::App& app, int argc, char** argv);

// From now on SIGINT and SIGTERM set the stop flag (without SA_RESTART, so a blocking read or
// wait returns with EINTR and the loop around it sees the flag), and SIGPIPE is ignored.
void stop_on_signals();
bool stop_requested();
const std::atomic<bool>& stop_flag();  // for loops that take the flag itself

// A tool's main(): runs `run` and returns its status; an exception escaping it is printed as
// "<name>: <what>" on stderr and exits kDataError.
int main_of(const std::string& name, const std::function<int()>& run);

}  // namespace zeus::hal::cli
