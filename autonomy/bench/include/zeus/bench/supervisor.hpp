// The bench's process supervisor. Every child runs in its own process group (so a terminal's
// Ctrl-C reaches only the supervisor, which then stops them in order) with PR_SET_PDEATHSIG =
// SIGTERM (the kernel stops it if the supervisor dies, even by SIGKILL), stdin from /dev/null
// and stdout+stderr into its own log. A watchdog process, started first, outlives the
// supervisor only to SIGKILL any child group still alive 20 s after the supervisor died.
// A crash of the supervisor itself (SIGSEGV, SIGABRT, ...) stops the children in order from
// the signal handler before the crash proceeds.
//
// Stop order: the supervisor (zeusd: while engaged it brings the car to a standstill, so the
// simulated car must still answer), then the clients, then the devices (simulators).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "zeus/bench/console.hpp"

namespace zeus::bench {

enum class Role { kSupervisor, kClient, kDevice };

struct ChildSpec {
  std::string name;               // "zeusd", "vehicle-sim", ...
  std::vector<std::string> argv;  // argv[0] is the executable's path
  Role role = Role::kDevice;
  // A client may finish by itself: exit 0 is then reported, not an error.
  bool may_finish = false;
  // Nice value for the processes whose timing the safety core judges (zeusd, the simulated car,
  // the commanding client), so a build beside the bench does not stall them into a safe stop;
  // where raising priority is not permitted the child runs at 0 and the bench says so.
  int nice = 0;
  std::vector<std::string> env;  // NAME=VALUE for this child, over the bench's environment
};

struct ExitInfo {
  std::string name;
  int status = 0;        // waitpid status
  std::string describe;  // "exit 1", "killed by SIGSEGV"
  std::string log_tail;  // its last lines
  std::filesystem::path log;
  bool expected = false;  // a client that may finish, with exit 0
};

// Why the run ended.
enum class StopCause { kSignal, kPipe, kDuration, kChildDied, kClientFinished, kAsked };

class Supervisor {
 public:
  // Blocks INT, TERM, HUP and CHLD (taken through a signalfd), ignores PIPE, installs the
  // crash handler and starts the watchdog. Call before any thread exists (the mask is
  // inherited by threads made later).
  Supervisor(Console& console, std::filesystem::path run_dir);
  ~Supervisor();  // stops whatever still runs
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // Starts a child; throws hal::ConfigError when it cannot be executed (the reason named).
  pid_t start(const ChildSpec& spec);
  bool running(const std::string& name) const;
  std::filesystem::path log_of(const std::string& name) const;

  // Waits for a signal, a child's exit, the duration or `stop_when`; calls `tick` about once a
  // second and `on_exit` for each child that exits. Returns what ended the run.
  struct Hooks {
    std::function<void()> tick;
    std::function<void(const ExitInfo&)> on_exit;
    std::function<bool()> stop_when;  // polled each tick; true ends the run (kAsked)
  };
  StopCause run(std::optional<std::chrono::duration<double>> duration, const Hooks& hooks);
  const std::string& stop_detail() const { return stop_detail_; }

  // Stops every child in order, each with SIGTERM to its group, then SIGKILL after its grace
  // (zeusd 20 s, others 5 s); reports each. Idempotent.
  void stop_all();

  // Waits up to `timeout` for a named child to exit by itself (a finishing client).
  bool wait_for_exit(const std::string& name, std::chrono::milliseconds timeout);

 private:
  struct Child {
    ChildSpec spec;
    pid_t pid = -1;
    std::filesystem::path log;
    bool alive = false;
  };
  void reap(const Hooks* hooks);
  void stop_one(Child& child, std::chrono::seconds grace);
  void watchdog_message(const std::string& text);
  ExitInfo exit_info(const Child& child, int status) const;

  Console& console_;
  std::filesystem::path run_dir_;
  int signal_fd_ = -1;
  int watchdog_fd_ = -1;
  pid_t watchdog_pid_ = -1;
  std::vector<Child> children_;
  std::string stop_detail_;
  bool stopped_ = false;
};

// Blocks INT, TERM, HUP and CHLD in the calling thread, so threads made from then on (a
// library's worker pool, e.g. libosmium's while the scenario's map is read) never take them:
// call first in main, before anything can start a thread; the Supervisor takes them later.
void block_supervisor_signals();

// "exit 3", "killed by SIGKILL", from a waitpid status.
std::string describe_status(int status);
// The last `lines` lines of a file ("" when unreadable).
std::string tail_of(const std::filesystem::path& path, int lines);

}  // namespace zeus::bench
