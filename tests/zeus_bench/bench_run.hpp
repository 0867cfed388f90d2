// One zeus-bench process as a user's shell runs it: stdout into a pipe the test reads (and can
// close, as `| head -3` does), stderr into a file. The test process is a child subreaper, so
// whatever the bench leaves behind is re-parented here and can be counted and reaped.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace zeus::bench::test {

class BenchRun {
 public:
  BenchRun(std::vector<std::string> args, const std::filesystem::path& dir,
           std::vector<std::string> env = {});
  ~BenchRun();  // SIGKILLs the bench and every child it logged, if still alive

  pid_t pid() const { return pid_; }
  // Reads stdout until `needle` appears (true) or the timeout/EOF (false).
  bool read_until(const std::string& needle, std::chrono::milliseconds timeout);
  int lines_read() const;
  void close_stdout();  // the pipe's reader goes away
  void signal(int sig);
  // The wait status, or nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  const std::string& output() const { return out_; }
  std::string stderr_text() const;
  // The session's directory (from its first line) and bench.log.
  std::filesystem::path run_dir() const;
  std::string session_log() const;
  // name -> pid of every child the bench started (from bench.log).
  std::vector<std::pair<std::string, pid_t>> children() const;

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string out_;
  std::filesystem::path err_path_;
  std::optional<int> status_;
};

// Whether a process (or any process of its group) still exists; zombies count as gone.
bool alive(pid_t pid);
// Waits until none of the pids lives (reaping re-parented ones); returns the living ones.
std::vector<std::string> survivors(const std::vector<std::pair<std::string, pid_t>>& children,
                                   std::chrono::milliseconds timeout);
std::filesystem::path bench_binary();

}  // namespace zeus::bench::test
