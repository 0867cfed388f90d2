#include "fd.hpp"

#include <sys/epoll.h>
#include <sys/timerfd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "zeus/io/byte_stream.hpp"

namespace zeus::io::detail {

std::string errno_text() {
  return std::strerror(errno);
}

Fd make_timer(const std::string& uri) {
  Fd fd(timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC));
  if (!fd.valid()) throw IoError(uri + ": timerfd_create: " + errno_text());
  return fd;
}

void arm_timer(int timer_fd, std::int64_t delay_ns, std::int64_t interval_ns) {
  auto to_ts = [](std::int64_t ns) {
    return timespec{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
  };
  itimerspec spec{};
  spec.it_value = to_ts(delay_ns > 0 ? delay_ns : 1);
  spec.it_interval = to_ts(interval_ns);
  timerfd_settime(timer_fd, 0, &spec, nullptr);
}

std::uint64_t drain_timer(int timer_fd) {
  std::uint64_t expirations = 0;
  if (::read(timer_fd, &expirations, sizeof expirations) != sizeof expirations) return 0;
  return expirations;
}

Fd make_epoll(const std::string& uri) {
  Fd fd(epoll_create1(EPOLL_CLOEXEC));
  if (!fd.valid()) throw IoError(uri + ": epoll_create1: " + errno_text());
  return fd;
}

void epoll_set(int epoll_fd, int fd, std::uint32_t events, const std::string& uri) {
  epoll_event ev{};
  ev.events = events;
  ev.data.fd = fd;
  if (epoll_ctl(epoll_fd, EPOLL_CTL_MOD, fd, &ev) == 0) return;
  if (errno == ENOENT && epoll_ctl(epoll_fd, EPOLL_CTL_ADD, fd, &ev) == 0) return;
  throw IoError(uri + ": epoll_ctl: " + errno_text());
}

void epoll_remove(int epoll_fd, int fd) {
  epoll_ctl(epoll_fd, EPOLL_CTL_DEL, fd, nullptr);
}

}  // namespace zeus::io::detail
