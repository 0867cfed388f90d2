#include "bench_run.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "support/child_process.hpp"

namespace zeus::bench::test {

using namespace std::chrono_literals;

std::filesystem::path bench_binary() {
  return itest::binary("zeus-bench");
}

BenchRun::BenchRun(std::vector<std::string> args, const std::filesystem::path& dir,
                   std::vector<std::string> env) {
  static const bool subreaper = ::prctl(PR_SET_CHILD_SUBREAPER, 1) == 0;
  (void)subreaper;
  err_path_ = dir / "stderr.log";
  std::vector<std::string> argv{bench_binary().string()};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  std::vector<std::string> envs;
  for (char** e = environ; *e; ++e) {
    const std::string entry = *e;
    if (entry.rfind("ZEUS_BENCH_", 0) == 0 || entry.rfind("ZEUS_DDS_DOMAIN=", 0) == 0) continue;
    envs.push_back(entry);
  }
  envs.insert(envs.end(), env.begin(), env.end());
  std::vector<char*> cenv;
  for (auto& e : envs) cenv.push_back(e.data());
  cenv.push_back(nullptr);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe");
  const int err = ::open(err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  pid_ = ::fork();
  if (pid_ == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(err, STDERR_FILENO);
    ::execve(cargv[0], cargv.data(), cenv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  ::close(err);
  out_fd_ = fds[0];
}

BenchRun::~BenchRun() {
  if (!status_) {
    const auto kids = children();
    ::kill(pid_, SIGKILL);
    for (const auto& [name, pid] : kids) ::kill(-pid, SIGKILL);
    wait(5s);
  }
  close_stdout();
}

bool BenchRun::read_until(const std::string& needle, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (out_.find(needle) == std::string::npos) {
    if (out_fd_ < 0) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        until - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd pfd{out_fd_, POLLIN, 0};
    if (::poll(&pfd, 1, static_cast<int>(left.count())) <= 0) continue;
    char buf[4096];
    const ssize_t n = ::read(out_fd_, buf, sizeof buf);
    if (n <= 0) return out_.find(needle) != std::string::npos;
    out_.append(buf, static_cast<std::size_t>(n));
  }
  return true;
}

int BenchRun::lines_read() const {
  return static_cast<int>(std::count(out_.begin(), out_.end(), '\n'));
}

void BenchRun::close_stdout() {
  if (out_fd_ >= 0) ::close(out_fd_);
  out_fd_ = -1;
}

void BenchRun::signal(int sig) {
  ::kill(pid_, sig);
}

std::optional<int> BenchRun::wait(std::chrono::milliseconds timeout) {
  if (status_) return status_;
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) return status_ = st;
    if (out_fd_ >= 0) {  // keep the pipe drained so the bench never blocks on a full pipe
      pollfd pfd{out_fd_, POLLIN, 0};
      if (::poll(&pfd, 1, 0) > 0) {
        char buf[4096];
        const ssize_t n = ::read(out_fd_, buf, sizeof buf);
        if (n > 0) out_.append(buf, static_cast<std::size_t>(n));
      }
    }
    std::this_thread::sleep_for(20ms);
  }
  return std::nullopt;
}

std::string BenchRun::stderr_text() const {
  std::ifstream in(err_path_);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::filesystem::path BenchRun::run_dir() const {
  std::smatch m;
  static const std::regex logs_in("logs in (\\S+)");
  std::string text = out_;
  if (std::regex_search(text, m, logs_in)) return m[1].str();
  return {};
}

std::string BenchRun::session_log() const {
  const auto dir = run_dir();
  if (dir.empty()) return "";
  std::ifstream in(dir / "bench.log");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::pair<std::string, pid_t>> BenchRun::children() const {
  std::vector<std::pair<std::string, pid_t>> result;
  static const std::regex started("started (\\S+) \\(pid (\\d+)\\)");
  const std::string log = session_log();
  for (auto it = std::sregex_iterator(log.begin(), log.end(), started);
       it != std::sregex_iterator(); ++it)
    result.emplace_back((*it)[1].str(), static_cast<pid_t>(std::stol((*it)[2].str())));
  return result;
}

bool alive(pid_t pid) {
  if (::kill(-pid, 0) == 0) {
    // A group member that is a zombie is gone for our purposes; look at the leader.
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const auto close = text.rfind(')');
    if (close == std::string::npos) return true;  // the leader is gone, another member lives
    return text.size() > close + 2 && text[close + 2] != 'Z';
  }
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  return close != std::string::npos && text.size() > close + 2 && text[close + 2] != 'Z';
}

std::vector<std::string> survivors(const std::vector<std::pair<std::string, pid_t>>& children,
                                   std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  std::vector<std::string> living;
  do {
    while (::waitpid(-1, nullptr, WNOHANG) > 0) {
    }
    living.clear();
    for (const auto& [name, pid] : children) {
      if (alive(pid)) living.push_back(name + " (pid " + std::to_string(pid) + ")");
    }
    if (living.empty()) return living;
    std::this_thread::sleep_for(50ms);
  } while (std::chrono::steady_clock::now() < until);
  return living;
}

}  // namespace zeus::bench::test
