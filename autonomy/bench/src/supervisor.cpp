#include "zeus/bench/supervisor.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <deque>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "zeus/hal/config_error.hpp"

namespace zeus::bench {

namespace {

using namespace std::chrono_literals;

// What the crash handler needs, in plain arrays (nothing else is safe in a signal handler).
constexpr int kMaxChildren = 32;
std::array<std::atomic<pid_t>, kMaxChildren> g_pids{};
std::array<std::atomic<int>, kMaxChildren> g_roles{};

void pause_ms(long ms) {
  timespec ts{ms / 1000, (ms % 1000) * 1000000L};
  while (::nanosleep(&ts, &ts) != 0 && errno == EINTR) {
  }
}

// Signals a group and waits (reaping) until its leader is gone or `ms` passed.
void stop_group_now(pid_t pid, long ms) {
  ::kill(-pid, SIGTERM);
  for (long waited = 0; waited < ms; waited += 20) {
    if (::waitpid(pid, nullptr, WNOHANG) == pid || ::kill(pid, 0) != 0) break;
    pause_ms(20);
  }
  ::kill(-pid, SIGKILL);
  ::waitpid(pid, nullptr, WNOHANG);
}

// The supervisor crashed: stop the children in order with async-signal-safe calls only,
// then let the crash take its course (core dump, exit status).
void on_crash(int sig) {
  static const char msg[] = "\n[bench] the bench supervisor crashed; stopping its children\n";
  [[maybe_unused]] auto ignored = ::write(STDERR_FILENO, msg, sizeof msg - 1);
  for (int role = 0; role <= static_cast<int>(Role::kDevice); ++role) {
    for (int i = 0; i < kMaxChildren; ++i) {
      const pid_t pid = g_pids[i].load();
      if (pid > 0 && g_roles[i].load() == role) stop_group_now(pid, role == 0 ? 20000 : 5000);
    }
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

// The watchdog: reads "+PGID" / "-PGID" lines; "done" ends it quietly. End of file without
// "done" means the supervisor died without stopping its children: the kernel has sent them
// SIGTERM (PR_SET_PDEATHSIG); whatever group is still alive 20 s later is killed.
[[noreturn]] void watchdog_main(int fd) {
  ::setpgid(0, 0);
  for (int s : {SIGINT, SIGHUP, SIGTERM, SIGPIPE}) ::signal(s, SIG_IGN);
  std::vector<pid_t> groups;
  std::string buffer;
  char chunk[256];
  for (;;) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    buffer.append(chunk, static_cast<std::size_t>(n));
    for (auto nl = buffer.find('\n'); nl != std::string::npos; nl = buffer.find('\n')) {
      const std::string line = buffer.substr(0, nl);
      buffer.erase(0, nl + 1);
      if (line == "done") ::_exit(0);
      if (line.size() > 1) {
        const pid_t pgid = static_cast<pid_t>(std::stol(line.substr(1)));
        if (line[0] == '+') groups.push_back(pgid);
        if (line[0] == '-') std::erase(groups, pgid);
      }
    }
  }
  for (pid_t g : groups) ::kill(-g, SIGTERM);
  for (int waited = 0; waited < 200; ++waited) {
    bool any = false;
    for (pid_t g : groups) any = any || ::kill(-g, 0) == 0;
    if (!any) ::_exit(0);
    pause_ms(100);
  }
  for (pid_t g : groups) ::kill(-g, SIGKILL);
  ::_exit(0);
}

const char* signal_name(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  return abbrev ? abbrev : "?";
}

}  // namespace

std::string describe_status(int status) {
  if (WIFEXITED(status)) return fmt::format("exit {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return fmt::format("killed by SIG{}{}", signal_name(WTERMSIG(status)),
                       WCOREDUMP(status) ? ", core dumped" : "");
  return fmt::format("status {:#x}", status);
}

std::string tail_of(const std::filesystem::path& path, int lines) {
  std::ifstream in(path);
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    last.push_back(std::move(line));
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::string text;
  for (const auto& l : last) text += "    | " + l + "\n";
  return text;
}

namespace {
sigset_t supervisor_signals() {
  sigset_t set;
  sigemptyset(&set);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGCHLD}) sigaddset(&set, s);
  return set;
}
}  // namespace

void block_supervisor_signals() {
  const sigset_t set = supervisor_signals();
  if (::pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) throw std::runtime_error("sigmask");
}

Supervisor::Supervisor(Console& console, std::filesystem::path run_dir)
    : console_(console), run_dir_(std::move(run_dir)) {
  block_supervisor_signals();
  const sigset_t set = supervisor_signals();
  signal_fd_ = ::signalfd(-1, &set, SFD_CLOEXEC | SFD_NONBLOCK);
  if (signal_fd_ < 0) throw hal::ConfigError(fmt::format("signalfd: {}", std::strerror(errno)));
  ::signal(SIGPIPE, SIG_IGN);
  struct sigaction crash {};
  crash.sa_handler = on_crash;
  crash.sa_flags = SA_RESETHAND;
  for (int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::sigaction(s, &crash, nullptr);

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw hal::ConfigError("pipe");
  watchdog_pid_ = ::fork();
  if (watchdog_pid_ < 0) throw hal::ConfigError(fmt::format("fork: {}", std::strerror(errno)));
  if (watchdog_pid_ == 0) {
    ::close(fds[1]);
    watchdog_main(fds[0]);
  }
  ::close(fds[0]);
  watchdog_fd_ = fds[1];
}

Supervisor::~Supervisor() {
  stop_all();
  watchdog_message("done");
  if (watchdog_fd_ >= 0) ::close(watchdog_fd_);
  if (watchdog_pid_ > 0) ::waitpid(watchdog_pid_, nullptr, 0);
  if (signal_fd_ >= 0) ::close(signal_fd_);
}

void Supervisor::watchdog_message(const std::string& text) {
  if (watchdog_fd_ < 0) return;
  const std::string line = text + "\n";
  [[maybe_unused]] auto n = ::write(watchdog_fd_, line.data(), line.size());
}

pid_t Supervisor::start(const ChildSpec& spec) {
  if (children_.size() >= kMaxChildren) throw std::runtime_error("too many children");
  Child child{spec, -1, run_dir_ / (spec.name + ".log"), false};
  // Everything the child needs is prepared here: after fork only async-signal-safe calls.
  std::vector<char*> argv;
  for (const auto& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // The bench's environment, with the child's own variables replacing those of the same name.
  std::vector<std::string> env_text;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string_view entry(*e);
    const auto name = entry.substr(0, entry.find('='));
    bool replaced = false;
    for (const auto& mine : spec.env) replaced |= mine.starts_with(std::string(name) + "=");
    if (!replaced) env_text.emplace_back(entry);
  }
  env_text.insert(env_text.end(), spec.env.begin(), spec.env.end());
  std::vector<char*> envp;
  for (auto& e : env_text) envp.push_back(e.data());
  envp.push_back(nullptr);
  const int log_fd = ::open(child.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0)
    throw hal::ConfigError(fmt::format("{}: {}", child.log.string(), std::strerror(errno)));
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  int report[2];  // the exec's errno comes back through this pipe; EOF = exec succeeded
  if (::pipe2(report, O_CLOEXEC) != 0) throw hal::ConfigError("pipe");
  const pid_t parent = ::getpid();
  sigset_t none;
  sigemptyset(&none);
  const int nice = spec.nice;

  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // the supervisor died before the prctl
    ::dup2(null_fd, STDIN_FILENO);
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    for (int s :
         {SIGPIPE, SIGINT, SIGTERM, SIGHUP, SIGCHLD, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT})
      ::signal(s, SIG_DFL);
    ::pthread_sigmask(SIG_SETMASK, &none, nullptr);
    if (nice != 0) ::setpriority(PRIO_PROCESS, 0, nice);  // before exec: every thread inherits it
    ::execve(argv[0], argv.data(), envp.data());
    const int e = errno;
    [[maybe_unused]] auto n = ::write(report[1], &e, sizeof e);
    ::_exit(127);
  }
  ::close(report[1]);
  ::close(log_fd);
  ::close(null_fd);
  if (pid < 0) {
    ::close(report[0]);
    throw hal::ConfigError(fmt::format("fork: {}", std::strerror(errno)));
  }
  ::setpgid(pid, pid);  // also here, so the group exists before any signal is sent to it
  int exec_errno = 0;
  ssize_t got;
  do {
    got = ::read(report[0], &exec_errno, sizeof exec_errno);
  } while (got < 0 && errno == EINTR);
  ::close(report[0]);
  if (got == sizeof exec_errno) {
    ::waitpid(pid, nullptr, 0);
    throw hal::ConfigError(
        fmt::format("cannot run {} ({}): {}", spec.name, spec.argv[0], std::strerror(exec_errno)));
  }
  child.pid = pid;
  child.alive = true;
  const auto slot = children_.size();
  g_roles[slot] = static_cast<int>(spec.role);
  g_pids[slot] = pid;
  children_.push_back(std::move(child));
  watchdog_message(fmt::format("+{}", pid));
  std::string command;
  for (const auto& a : spec.argv) command += (command.empty() ? "" : " ") + a;
  console_.sayf("started {} (pid {}): {}", spec.name, pid, command);
  if (spec.nice != 0) {
    errno = 0;
    const int actual = ::getpriority(PRIO_PROCESS, static_cast<id_t>(pid));
    if (errno == 0 && actual != spec.nice)
      console_.warnf(
          "{} runs at nice {}, not {}: raising priority is not permitted here, so load beside "
          "the bench can stall it",
          spec.name, got, spec.nice);
  }
  return pid;
}

bool Supervisor::running(const std::string& name) const {
  for (const auto& c : children_) {
    if (c.spec.name == name) return c.alive;
  }
  return false;
}

std::filesystem::path Supervisor::log_of(const std::string& name) const {
  for (const auto& c : children_) {
    if (c.spec.name == name) return c.log;
  }
  return {};
}

ExitInfo Supervisor::exit_info(const Child& child, int status) const {
  ExitInfo info;
  info.name = child.spec.name;
  info.status = status;
  info.describe = describe_status(status);
  info.log = child.log;
  info.log_tail = tail_of(child.log, 12);
  info.expected = child.spec.may_finish && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return info;
}

void Supervisor::reap(const Hooks* hooks) {
  for (std::size_t i = 0; i < children_.size(); ++i) {
    auto& c = children_[i];
    if (!c.alive) continue;
    int status = 0;
    if (::waitpid(c.pid, &status, WNOHANG) != c.pid) continue;
    c.alive = false;
    g_pids[i] = 0;
    ::kill(-c.pid, SIGKILL);  // anything it left in its group
    watchdog_message(fmt::format("-{}", c.pid));
    if (hooks && hooks->on_exit) hooks->on_exit(exit_info(c, status));
  }
}

StopCause Supervisor::run(std::optional<std::chrono::duration<double>> duration,
                          const Hooks& hooks) {
  const auto start = std::chrono::steady_clock::now();
  auto next_tick = start + 1s;
  for (;;) {
    const auto now = std::chrono::steady_clock::now();
    if (duration && now - start >= *duration) {
      stop_detail_ = fmt::format("--duration {:g} s elapsed", duration->count());
      return StopCause::kDuration;
    }
    if (now >= next_tick) {
      next_tick += 1s;
      if (hooks.tick) hooks.tick();
      if (console_.lost()) {
        stop_detail_ = "stdout was closed (the pipe's reader ended)";
        return StopCause::kPipe;
      }
      if (hooks.stop_when && hooks.stop_when()) return StopCause::kAsked;
    }
    pollfd pfd{signal_fd_, POLLIN, 0};
    const auto wait_ms =
        std::chrono::duration_cast<std::chrono::milliseconds>(next_tick - now).count();
    ::poll(&pfd, 1, static_cast<int>(std::max<long long>(1, std::min<long long>(wait_ms, 1000))));
    signalfd_siginfo info{};
    while (::read(signal_fd_, &info, sizeof info) == sizeof info) {
      if (info.ssi_signo == SIGCHLD) continue;
      stop_detail_ = fmt::format("SIG{} from pid {}", signal_name(static_cast<int>(info.ssi_signo)),
                                 info.ssi_pid);
      return StopCause::kSignal;
    }
    bool died = false;
    std::string died_name;
    Hooks wrapped = hooks;
    wrapped.on_exit = [&](const ExitInfo& e) {
      if (hooks.on_exit) hooks.on_exit(e);
      if (!e.expected) {
        died = true;
        died_name = e.name;
      }
    };
    reap(&wrapped);
    if (died) {
      stop_detail_ = died_name + " exited unexpectedly";
      return StopCause::kChildDied;
    }
    if (console_.lost()) {
      stop_detail_ = "stdout was closed (the pipe's reader ended)";
      return StopCause::kPipe;
    }
  }
}

bool Supervisor::wait_for_exit(const std::string& name, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    reap(nullptr);
    if (!running(name)) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

void Supervisor::stop_one(Child& c, std::chrono::seconds grace) {
  const auto index = static_cast<std::size_t>(&c - children_.data());
  if (!c.alive) return;
  int status = 0;
  if (::waitpid(c.pid, &status, WNOHANG) == c.pid) {
    c.alive = false;
  } else {
    ::kill(-c.pid, SIGTERM);
    const auto until = std::chrono::steady_clock::now() + grace;
    bool said = false;
    while (c.alive && std::chrono::steady_clock::now() < until) {
      if (::waitpid(c.pid, &status, WNOHANG) == c.pid) {
        c.alive = false;
        break;
      }
      if (!said && c.spec.role == Role::kSupervisor &&
          std::chrono::steady_clock::now() > until - grace + 2s) {
        console_.sayf("waiting for {} to bring the car to a stop (up to {} s)", c.spec.name,
                      grace.count());
        said = true;
      }
      std::this_thread::sleep_for(20ms);
    }
    if (c.alive) {
      console_.warnf("{} did not stop within {} s of SIGTERM; killing it", c.spec.name,
                     grace.count());
      ::kill(-c.pid, SIGKILL);
      ::waitpid(c.pid, &status, 0);
      c.alive = false;
    }
  }
  ::kill(-c.pid, SIGKILL);  // the rest of its group, if it left any
  g_pids[index] = 0;
  watchdog_message(fmt::format("-{}", c.pid));
  console_.sayf("stopped {} ({})", c.spec.name, describe_status(status));
}

void Supervisor::stop_all() {
  if (stopped_) return;
  stopped_ = true;
  reap(nullptr);
  for (Role role : {Role::kSupervisor, Role::kClient, Role::kDevice}) {
    for (auto& c : children_) {
      if (c.spec.role == role) stop_one(c, role == Role::kSupervisor ? 20s : 5s);
    }
  }
}

}  // namespace zeus::bench
