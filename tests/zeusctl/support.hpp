// What the zeusctl integration tests share: a private tmux server (panes are real terminals,
// as a user would have them) and small waits on text.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace zeus::zeusctl::test {

// A watcher that runs `cleanup` (sh) once this test process has died, e.g. killed by ctest's
// timeout before any destructor ran; destroying the watcher (the normal end) cancels it.
class Reaper {
 public:
  explicit Reaper(const std::string& cleanup);
  ~Reaper();
  Reaper(const Reaper&) = delete;
  Reaper& operator=(const Reaper&) = delete;

 private:
  int pid_ = -1;
};

// Runs argv (no shell), returns its stdout; exit status in *status when given.
std::string run_capture(const std::vector<std::string>& argv, int* status = nullptr);

// One tmux server on its own socket (-L name), without any user configuration; the
// destructor kills the server and so every process in its panes.
class Tmux {
 public:
  explicit Tmux(std::string socket_name);
  ~Tmux();
  Tmux(const Tmux&) = delete;
  Tmux& operator=(const Tmux&) = delete;

  static bool installed();
  // Starts the session with `command` (run by sh) in its first pane; returns the pane id.
  std::string start(const std::string& command);
  // Splits the window and runs `command` in the new pane; returns its pane id.
  std::string split(const std::string& command);
  // Types `line` into the pane and presses Enter.
  void type(const std::string& pane, const std::string& line);
  // The pane's screen (and its scroll-back with history), wrapped lines joined.
  std::string capture(const std::string& pane, bool history = true);
  // Waits until pred(capture(pane)) holds; false on timeout.
  bool wait_for(const std::string& pane, const std::function<bool(const std::string&)>& pred,
                std::chrono::milliseconds timeout, bool history = true);
  bool wait_for(const std::string& pane, const std::string& needle,
                std::chrono::milliseconds timeout, bool history = true);

 private:
  std::string tmux(std::vector<std::string> args);
  std::string socket_;
  bool started_ = false;
  std::unique_ptr<Reaper> reaper_;
};

}  // namespace zeus::zeusctl::test
