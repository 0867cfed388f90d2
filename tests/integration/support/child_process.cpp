#include "child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <thread>

extern char** environ;

namespace zeus::itest {

ChildProcess::ChildProcess(std::vector<std::string> argv, std::filesystem::path log_path,
                           std::vector<std::string> extra_env)
    : log_path_(std::move(log_path)) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  // Children start with no blocked signals even if the test blocked some.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);

  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  // extra_env overrides: getenv() returns the first match, so an inherited ZEUS_DDS_DOMAIN
  // (a developer's shell) would otherwise win over the test's own domain.
  const auto overridden = [&](std::string_view entry) {
    const auto eq = entry.find('=');
    if (eq == std::string_view::npos) return false;
    const auto name = entry.substr(0, eq + 1);
    return std::any_of(extra_env.begin(), extra_env.end(),
                       [&](const std::string& e) { return e.starts_with(name); });
  };
  std::vector<std::string> env_storage;
  for (char** e = environ; *e != nullptr; ++e) {
    if (!overridden(*e)) env_storage.emplace_back(*e);
  }
  for (auto& e : extra_env) env_storage.push_back(e);
  std::vector<char*> env;
  for (auto& e : env_storage) env.push_back(e.data());
  env.push_back(nullptr);

  const int rc = posix_spawn(&pid_, args[0], &actions, &attr, args.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    throw std::runtime_error("posix_spawn " + argv[0] + ": " + std::strerror(rc));
  }
}

ChildProcess::~ChildProcess() {
  if (running()) {
    ::kill(pid_, SIGKILL);
    wait(std::chrono::milliseconds(2000));
  }
}

bool ChildProcess::running() {
  if (status_) return false;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    status_ = status;
    return false;
  }
  return true;
}

void ChildProcess::set_nice(int nice_value) {
  ::setpriority(PRIO_PROCESS, static_cast<id_t>(pid_), nice_value);
}

void ChildProcess::signal(int signo) {
  if (running()) ::kill(pid_, signo);
}

std::optional<int> ChildProcess::wait(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status_;
}

std::optional<int> ChildProcess::exit_code(std::chrono::milliseconds timeout) {
  const auto status = wait(timeout);
  if (!status) return std::nullopt;
  if (WIFEXITED(*status)) return WEXITSTATUS(*status);
  if (WIFSIGNALED(*status)) return -WTERMSIG(*status);
  return std::nullopt;
}

std::string ChildProcess::log() const {
  std::ifstream in(log_path_);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool ChildProcess::wait_for_log(const std::function<bool(const std::string&)>& pred,
                                std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (pred(log())) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred(log());
}

bool ChildProcess::wait_for_log(const std::string& needle, std::chrono::milliseconds timeout) {
  return wait_for_log([&](const std::string& s) { return s.find(needle) != std::string::npos; },
                      timeout);
}

std::filesystem::path test_dir(const std::string& test_name) {
  // ZEUS_ITEST_DIR: where a build tree is read-only (tests/vm's guest mounts it so).
  const char* root = std::getenv("ZEUS_ITEST_DIR");
  const auto dir =
      (root != nullptr && *root != '\0' ? std::filesystem::path(root)
                                        : std::filesystem::path(ZEUS_BINARY_DIR) / "itest") /
      test_name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string unique_bus_name(const std::string& test_name) {
  return "itest-" + test_name + "-" + std::to_string(::getpid());
}

std::filesystem::path binary(const std::string& name) {
  const auto path = std::filesystem::path(ZEUS_BINARY_DIR) / "bin" / name;
  return std::filesystem::exists(path) ? path : std::filesystem::path();
}

}  // namespace zeus::itest
