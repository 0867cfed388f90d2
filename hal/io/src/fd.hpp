// RAII for a file descriptor plus small syscall helpers shared by the transports.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <string>
#include <utility>

namespace zeus::io::detail {

class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(Fd&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  Fd& operator=(Fd&& o) noexcept {
    if (this != &o) {
      reset();
      fd_ = std::exchange(o.fd_, -1);
    }
    return *this;
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { reset(); }
  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  void reset(int fd = -1) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = fd;
  }

 private:
  int fd_ = -1;
};

std::string errno_text();
// A CLOCK_MONOTONIC timerfd, non-blocking.
Fd make_timer(const std::string& uri);
// Arms a one-shot (interval_ns = 0) or periodic timer; delay_ns must be > 0.
void arm_timer(int timer_fd, std::int64_t delay_ns, std::int64_t interval_ns);
// Reads and discards the expiration count; returns it (0 if not expired).
std::uint64_t drain_timer(int timer_fd);
Fd make_epoll(const std::string& uri);
void epoll_set(int epoll_fd, int fd, std::uint32_t events, const std::string& uri);
void epoll_remove(int epoll_fd, int fd);

}  // namespace zeus::io::detail
