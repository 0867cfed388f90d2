// A driver's reading thread that its owner can always get rid of: finish() waits a bounded
// time for the body to return and joins it, or else detaches it, so a thread stuck in a device
// read (a V4L2 ioctl, a dead NFS pcap) can never hang the daemon's shutdown. The body must own
// (share) everything it touches, because a detached thread outlives its owner.
#pragma once

#include <chrono>
#include <functional>
#include <future>
#include <memory>
#include <thread>
#include <utility>

namespace zeus::hal {

class AbandonableThread {
 public:
  AbandonableThread() = default;
  ~AbandonableThread() {
    if (thread_.joinable()) thread_.detach();  // the owner did not finish(): never terminate()
  }
  AbandonableThread(const AbandonableThread&) = delete;
  AbandonableThread& operator=(const AbandonableThread&) = delete;

  // Runs `body` on a new thread. An exception escaping it ends the thread quietly (drivers
  // catch and report their own; this only keeps std::terminate away).
  // Call finish() before starting again; a still-running previous body is detached.
  void start(std::function<void()> body) {
    if (thread_.joinable()) thread_.detach();
    auto exited = std::make_shared<std::promise<void>>();
    exited_ = exited->get_future();
    thread_ = std::thread([body = std::move(body), exited] {
      try {
        body();
      } catch (...) {
      }
      exited->set_value();
    });
  }

  bool joinable() const { return thread_.joinable(); }

  // Waits up to `timeout` for the body to return. True: joined. False: still running,
  // detached (and no longer joinable).
  bool finish(std::chrono::milliseconds timeout) {
    if (!thread_.joinable()) return true;
    if (exited_.wait_for(timeout) == std::future_status::ready) {
      thread_.join();
      return true;
    }
    thread_.detach();
    return false;
  }

 private:
  std::thread thread_;
  std::future<void> exited_;
};

}  // namespace zeus::hal
