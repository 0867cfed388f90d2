// Real child processes for integration tests: spawned with posix_spawn, output captured to a
// log file, signalled, waited on with a timeout, killed (SIGKILL) if still alive at the end.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace zeus::itest {

class ChildProcess {
 public:
  // argv[0] is the executable path. stdout+stderr go to `log_path`.
  ChildProcess(std::vector<std::string> argv, std::filesystem::path log_path,
               std::vector<std::string> extra_env = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  void signal(int signo);
  // Raises/lowers the scheduling priority (nice value); real-time parts of the bench get
  // ahead of builds sharing the machine so timing assertions measure zeusd, not the load.
  void set_nice(int nice_value);
  // Waits for exit; returns the wait status (as from waitpid) or nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  // Exit code if it exited normally, -signal if killed by a signal, nullopt if still running.
  std::optional<int> exit_code(std::chrono::milliseconds timeout);
  std::string log() const;
  const std::filesystem::path& log_path() const { return log_path_; }
  // Waits until `pred(log())` holds or the timeout passes.
  bool wait_for_log(const std::function<bool(const std::string&)>& pred,
                    std::chrono::milliseconds timeout);
  bool wait_for_log(const std::string& needle, std::chrono::milliseconds timeout);

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::filesystem::path log_path_;
};

// A fresh directory under the build tree for one test's logs and files.
std::filesystem::path test_dir(const std::string& test_name);
// A vbus name unique to this process and test, so parallel ctest runs never share a bus.
std::string unique_bus_name(const std::string& test_name);
// Path of a built executable (build/bin/<name>); empty if it was not built.
std::filesystem::path binary(const std::string& name);

}  // namespace zeus::itest
