// Test helper: a child process with its stdout captured line by line (real processes, so the
// link is exercised across a process boundary as in production).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace zeus::link::test {

class ChildProcess {
 public:
  // argv[0] is the executable path; extra_env entries are "NAME=value".
  ChildProcess(std::vector<std::string> argv, std::vector<std::string> extra_env = {});
  ~ChildProcess();  // SIGTERM, then SIGKILL after 2 s
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // The first not-yet-matched stdout line containing `needle`, waiting at most `timeout`
  // (lines that did not match stay available to later calls; all are in history()).
  // nullopt on timeout or EOF.
  std::optional<std::string> wait_for_line(const std::string& needle,
                                           std::chrono::milliseconds timeout);
  const std::vector<std::string>& history() const { return history_; }
  std::string history_text() const;

  void kill_hard();  // SIGKILL now
  int wait_exit();   // exit status (128+signal when killed)
  pid_t pid() const { return pid_; }

 private:
  bool read_some(std::chrono::milliseconds timeout);

  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string buffer_;
  std::vector<std::string> lines_;  // unread complete lines
  std::vector<std::string> history_;
  bool exited_ = false;
  int status_ = 0;
};

// Runs a command to completion; returns its exit status and stdout+stderr.
struct RunResult {
  int status = -1;
  std::string output;
};
RunResult run(const std::vector<std::string>& argv, std::vector<std::string> extra_env = {},
              std::chrono::milliseconds timeout = std::chrono::seconds(10));

// A DDS domain id for this test process (10..209) so parallel ctest runs don't cross-talk;
// also exported as ZEUS_DDS_DOMAIN for children.
unsigned test_domain();
std::string domain_env();

std::string bin(const std::string& name);        // ZEUS_BINARY_DIR/bin/<name>
std::string tests_bin(const std::string& name);  // ZEUS_BINARY_DIR/tests/<name>

}  // namespace zeus::link::test
