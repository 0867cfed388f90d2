#include "zeus/hal/cli_tool.hpp"

#include <csignal>
#include <exception>
#include <iostream>

namespace zeus::hal::cli {
namespace {

std::atomic<bool> g_stop{false};

void on_signal(int) {
  g_stop = true;
}

}  // namespace

void describe(CLI::App& app, const std::string& name, const std::string& version,
              const std::string& examples) {
  app.footer(examples);
  app.set_version_flag("--version", name + " " + version);
}

std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsageError;  // prints the help, the version or the error
  }
  return std::nullopt;
}

void stop_on_signals() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

bool stop_requested() {
  return g_stop;
}

const std::atomic<bool>& stop_flag() {
  return g_stop;
}

int main_of(const std::string& name, const std::function<int()>& run) {
  try {
    return run();
  } catch (const std::exception& e) {  // e.g. std::bad_alloc, I/O stream failures
    std::cerr << name << ": " << e.what() << "\n";
    return kDataError;
  }
}

}  // namespace zeus::hal::cli
