#include "process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "zeus/testing/dds_domain.hpp"

namespace zeus::link::test {

namespace {

std::vector<char*> to_c(std::vector<std::string>& v) {
  std::vector<char*> out;
  for (auto& s : v) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

pid_t spawn(std::vector<std::string> argv, std::vector<std::string> extra_env, int* out_fd) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    setpgid(0, 0);  // own process group: kill reaches `ip netns exec` grandchildren too
    for (auto& e : extra_env) putenv(e.data());
    auto args = to_c(argv);
    execv(args[0], args.data());
    std::fprintf(stderr, "exec %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  close(fds[1]);
  *out_fd = fds[0];
  return pid;
}

int decode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

}  // namespace

ChildProcess::ChildProcess(std::vector<std::string> argv, std::vector<std::string> extra_env) {
  extra_env.push_back(domain_env());
  pid_ = spawn(std::move(argv), std::move(extra_env), &out_fd_);
}

ChildProcess::~ChildProcess() {
  if (!exited_) {
    ::kill(-pid_, SIGTERM);
    for (int i = 0; i < 200 && !exited_; ++i) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        status_ = decode(status);
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
    if (!exited_) {
      ::kill(-pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  if (out_fd_ >= 0) close(out_fd_);
}

bool ChildProcess::read_some(std::chrono::milliseconds timeout) {
  pollfd p{out_fd_, POLLIN, 0};
  if (poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return false;
  char buf[4096];
  const ssize_t n = read(out_fd_, buf, sizeof buf);
  if (n <= 0) return false;
  buffer_.append(buf, static_cast<std::size_t>(n));
  std::size_t pos;
  while ((pos = buffer_.find('\n')) != std::string::npos) {
    lines_.push_back(buffer_.substr(0, pos));
    history_.push_back(lines_.back());
    buffer_.erase(0, pos + 1);
  }
  return true;
}

std::optional<std::string> ChildProcess::wait_for_line(const std::string& needle,
                                                       std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    // Order-insensitive: lines that don't match stay for later waits.
    for (auto it = lines_.begin(); it != lines_.end(); ++it) {
      if (it->find(needle) != std::string::npos) {
        std::string line = *it;
        lines_.erase(it);
        return line;
      }
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    if (!read_some(left) && std::chrono::steady_clock::now() < deadline) {
      // EOF: nothing more will come.
      pollfd p{out_fd_, POLLIN, 0};
      if (poll(&p, 1, 0) > 0 && (p.revents & POLLHUP) && !(p.revents & POLLIN)) return std::nullopt;
    }
  }
}

std::string ChildProcess::history_text() const {
  std::string out;
  for (const auto& l : history_) out += l + "\n";
  return out;
}

void ChildProcess::kill_hard() {
  ::kill(-pid_, SIGKILL);
}

int ChildProcess::wait_exit() {
  if (!exited_) {
    int status = 0;
    waitpid(pid_, &status, 0);
    exited_ = true;
    status_ = decode(status);
  }
  return status_;
}

RunResult run(const std::vector<std::string>& argv, std::vector<std::string> extra_env,
              std::chrono::milliseconds timeout) {
  extra_env.push_back(domain_env());
  int fd = -1;
  const pid_t pid = spawn(argv, std::move(extra_env), &fd);
  RunResult result;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  char buf[4096];
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      ::kill(-pid, SIGKILL);
      result.output += "\n[timed out]";
      break;
    }
    if (poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n <= 0) break;
    result.output.append(buf, static_cast<std::size_t>(n));
  }
  close(fd);
  int status = 0;
  waitpid(pid, &status, 0);
  result.status = decode(status);
  return result;
}

unsigned test_domain() {
  static const zeus::testing::DdsDomainLease lease;  // held until the test process ends
  return lease.id();
}

std::string domain_env() {
  return "ZEUS_DDS_DOMAIN=" + std::to_string(test_domain());
}

std::string bin(const std::string& name) {
  return std::string(ZEUS_BINARY_DIR) + "/bin/" + name;
}
std::string tests_bin(const std::string& name) {
  return std::string(ZEUS_BINARY_DIR) + "/tests/" + name;
}

}  // namespace zeus::link::test
