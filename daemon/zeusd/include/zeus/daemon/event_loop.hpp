// The daemon's loop: one epoll set watching the step timer, the command watchdog timer, the
// signal fd and the CAN bus. Drivers never run here (they have their own threads) so nothing
// slow can sit between two control ticks.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <vector>

namespace zeus::daemon {

// Owns one file descriptor; closes it once.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  ~UniqueFd();

  int get() const { return fd_; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }
  explicit operator bool() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

class EventLoop {
 public:
  using Handler = std::function<void(std::uint32_t events)>;

  EventLoop();
  // Watches fd for `events` (EPOLLIN, ...); the handler runs on this thread.
  void add(int fd, std::uint32_t events, Handler handler);
  void remove(int fd);
  // Waits up to timeout_ms (-1 = forever) and dispatches; returns the number of handlers run.
  int run_once(int timeout_ms);

 private:
  UniqueFd epoll_;
  std::map<int, Handler> handlers_;
};

// CLOCK_MONOTONIC one-shot timer at an absolute time (re-armed or cancelled at will).
class OneShotTimer {
 public:
  OneShotTimer();
  int fd() const { return fd_.get(); }
  void arm_at(std::int64_t monotonic_ns);
  void cancel();
  bool armed() const { return armed_; }
  // Clears the expiration; true if the timer had fired.
  bool consume();

 private:
  UniqueFd fd_;
  bool armed_ = false;
};

// signalfd for the daemon's signals. Construct it before any thread starts: the signals are
// blocked in the calling thread and every thread created afterwards inherits the mask.
class SignalSet {
 public:
  explicit SignalSet(const std::vector<int>& signals);
  ~SignalSet();
  SignalSet(const SignalSet&) = delete;
  SignalSet& operator=(const SignalSet&) = delete;
  int fd() const { return fd_.get(); }
  // The next pending signal number, or nullopt when none is queued.
  std::optional<int> next();

 private:
  UniqueFd fd_;
  std::vector<int> signals_;
};

}  // namespace zeus::daemon
