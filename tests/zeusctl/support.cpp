#include "support.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace zeus::zeusctl::test {

// Output goes through a file, not a pipe: the tmux server forked by the first command keeps
// its stdout open, so a pipe would never reach end-of-file.
std::string run_capture(const std::vector<std::string>& argv, int* status) {
  char path[] = "/tmp/zeusctl-test-XXXXXX";
  const int out = ::mkstemp(path);
  if (out < 0) throw std::runtime_error("mkstemp: " + std::string(strerror(errno)));
  ::unlink(path);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out, STDOUT_FILENO);
  // Not inside the tester's own tmux: TMUX would point the client at that server.
  std::vector<char*> env;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, "TMUX=", 5) != 0) env.push_back(*e);
  }
  env.push_back(nullptr);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  int st = -1;
  if (rc == 0) ::waitpid(pid, &st, 0);
  if (status) *status = st;
  std::string text;
  char buf[4096];
  ssize_t n;
  ::lseek(out, 0, SEEK_SET);
  while ((n = ::read(out, buf, sizeof buf)) > 0) text.append(buf, static_cast<size_t>(n));
  ::close(out);
  return text;
}

Reaper::Reaper(const std::string& cleanup) {
  const std::string script = "while kill -0 " + std::to_string(::getpid()) +
                             " 2>/dev/null; do sleep 0.5; done; " + cleanup;
  const char* argv[] = {"/bin/sh", "-c", script.c_str(), nullptr};
  if (posix_spawn(&pid_, argv[0], nullptr, nullptr, const_cast<char**>(argv), environ) != 0) {
    pid_ = -1;
  }
}

Reaper::~Reaper() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
}

Tmux::Tmux(std::string socket_name) : socket_(std::move(socket_name)) {}

Tmux::~Tmux() {
  if (started_) tmux({"kill-server"});
}

bool Tmux::installed() {
  int status = -1;
  run_capture({"tmux", "-V"}, &status);
  return status == 0;
}

std::string Tmux::tmux(std::vector<std::string> args) {
  args.insert(args.begin(), {"tmux", "-L", socket_, "-f", "/dev/null"});
  return run_capture(args);
}

namespace {
std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}
}  // namespace

std::string Tmux::start(const std::string& command) {
  started_ = true;
  reaper_ = std::make_unique<Reaper>("tmux -L " + socket_ + " kill-server");
  const auto pane =
      trim(tmux({"new-session", "-d", "-x", "160", "-y", "60", "-P", "-F", "#{pane_id}", command}));
  // A pane whose program exited stays readable.
  tmux({"set-option", "-g", "remain-on-exit", "on"});
  return pane;
}

std::string Tmux::split(const std::string& command) {
  return trim(tmux({"split-window", "-v", "-P", "-F", "#{pane_id}", command}));
}

void Tmux::type(const std::string& pane, const std::string& line) {
  tmux({"send-keys", "-t", pane, "-l", line});
  tmux({"send-keys", "-t", pane, "Enter"});
}

std::string Tmux::capture(const std::string& pane, bool history) {
  if (!history) return tmux({"capture-pane", "-p", "-J", "-t", pane});
  return tmux({"capture-pane", "-p", "-J", "-S", "-2000", "-t", pane});
}

bool Tmux::wait_for(const std::string& pane, const std::function<bool(const std::string&)>& pred,
                    std::chrono::milliseconds timeout, bool history) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (pred(capture(pane, history))) return true;
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

bool Tmux::wait_for(const std::string& pane, const std::string& needle,
                    std::chrono::milliseconds timeout, bool history) {
  return wait_for(
      pane, [&](const std::string& text) { return text.find(needle) != std::string::npos; },
      timeout, history);
}

}  // namespace zeus::zeusctl::test
