#include "zeus/daemon/event_loop.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <sys/epoll.h>
#include <sys/signalfd.h>
#include <sys/timerfd.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace zeus::daemon {

namespace {
[[noreturn]] void throw_errno(const char* what) {
  throw std::system_error(errno, std::generic_category(), what);
}
}  // namespace

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.release();
  }
  return *this;
}

UniqueFd::~UniqueFd() {
  if (fd_ >= 0) ::close(fd_);
}

EventLoop::EventLoop() : epoll_(::epoll_create1(EPOLL_CLOEXEC)) {
  if (!epoll_) throw_errno("epoll_create1");
}

void EventLoop::add(int fd, std::uint32_t events, Handler handler) {
  epoll_event ev{};
  ev.events = events;
  ev.data.fd = fd;
  if (::epoll_ctl(epoll_.get(), EPOLL_CTL_ADD, fd, &ev) != 0) throw_errno("epoll_ctl(ADD)");
  handlers_[fd] = std::move(handler);
}

void EventLoop::remove(int fd) {
  ::epoll_ctl(epoll_.get(), EPOLL_CTL_DEL, fd, nullptr);
  handlers_.erase(fd);
}

int EventLoop::run_once(int timeout_ms) {
  std::array<epoll_event, 16> events{};
  const int n =
      ::epoll_wait(epoll_.get(), events.data(), static_cast<int>(events.size()), timeout_ms);
  if (n < 0) {
    if (errno == EINTR) return 0;
    throw_errno("epoll_wait");
  }
  int ran = 0;
  for (int i = 0; i < n; ++i) {
    // Look the handler up per event: an earlier handler in this batch may have removed it.
    const auto it = handlers_.find(events[static_cast<std::size_t>(i)].data.fd);
    if (it == handlers_.end()) continue;
    const Handler handler = it->second;  // copy: the handler may remove itself
    handler(events[static_cast<std::size_t>(i)].events);
    ++ran;
  }
  return ran;
}

OneShotTimer::OneShotTimer() : fd_(::timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC)) {
  if (!fd_) throw_errno("timerfd_create");
}

void OneShotTimer::arm_at(std::int64_t monotonic_ns) {
  itimerspec spec{};
  spec.it_value.tv_sec = monotonic_ns / 1'000'000'000;
  spec.it_value.tv_nsec = monotonic_ns % 1'000'000'000;
  if (spec.it_value.tv_sec == 0 && spec.it_value.tv_nsec == 0) spec.it_value.tv_nsec = 1;
  if (::timerfd_settime(fd_.get(), TFD_TIMER_ABSTIME, &spec, nullptr) != 0) {
    throw_errno("timerfd_settime");
  }
  armed_ = true;
}

void OneShotTimer::cancel() {
  itimerspec spec{};
  ::timerfd_settime(fd_.get(), 0, &spec, nullptr);
  armed_ = false;
}

bool OneShotTimer::consume() {
  std::uint64_t expirations = 0;
  const bool fired = ::read(fd_.get(), &expirations, sizeof expirations) ==
                     static_cast<ssize_t>(sizeof expirations);
  if (fired) armed_ = false;
  return fired;
}

SignalSet::SignalSet(const std::vector<int>& signals) : signals_(signals) {
  sigset_t mask;
  sigemptyset(&mask);
  for (const int s : signals) sigaddset(&mask, s);
  if (::pthread_sigmask(SIG_BLOCK, &mask, nullptr) != 0) throw_errno("pthread_sigmask");
  fd_ = UniqueFd(::signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC));
  if (!fd_) throw_errno("signalfd");
}

SignalSet::~SignalSet() {
  sigset_t mask;
  sigemptyset(&mask);
  for (const int s : signals_) sigaddset(&mask, s);
  ::pthread_sigmask(SIG_UNBLOCK, &mask, nullptr);
}

std::optional<int> SignalSet::next() {
  signalfd_siginfo info{};
  const ssize_t n = ::read(fd_.get(), &info, sizeof info);
  if (n != static_cast<ssize_t>(sizeof info)) return std::nullopt;
  return static_cast<int>(info.ssi_signo);
}

}  // namespace zeus::daemon
