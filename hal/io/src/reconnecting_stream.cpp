// serial: and tcp: share one shape: an internal epoll holding either the live fd or a
// back-off timer, so fd() stays stable while the link drops and comes back.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/epoll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>

#include "fd.hpp"
#include "streams.hpp"
#include "zeus/hal/backoff.hpp"
#include "zeus/io/serial.hpp"

namespace zeus::io::detail {
namespace {

class ReconnectingStream : public ByteStream {
 public:
  ReconnectingStream(const hal::Uri& uri, std::int64_t min_backoff_ms, std::int64_t max_backoff_ms)
      : ByteStream(uri.text),
        epoll_(make_epoll(uri.text)),
        timer_(make_timer(uri.text)),
        backoff_(min_backoff_ms * 1'000'000, max_backoff_ms * 1'000'000) {
    epoll_set(epoll_.get(), timer_.get(), EPOLLIN, this->uri());
  }

  int fd() const override { return epoll_.get(); }
  bool connected() const override { return live_.valid() && !connecting_; }
  std::string last_error() const { return last_error_; }

  ReadResult read(std::span<std::uint8_t> out) override {
    if (drain_timer(timer_.get()) > 0 && !live_.valid()) attempt();
    if (!live_.valid()) return {0, ReadStatus::kDisconnected};
    if (connecting_) {
      if (!finish_connect())
        return {0, live_.valid() ? ReadStatus::kWouldBlock : ReadStatus::kDisconnected};
    }
    const ssize_t n = ::read(live_.get(), out.data(), out.size());
    if (n > 0) return {static_cast<std::size_t>(n), ReadStatus::kData};
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
      return {0, ReadStatus::kWouldBlock};
    }
    drop(n == 0 ? "closed by peer" : errno_text());
    return {0, ReadStatus::kDisconnected};
  }

  std::size_t write(std::span<const std::uint8_t> data) override {
    if (!connected()) return 0;
    const ssize_t n = send_or_write(data);
    if (n >= 0) return static_cast<std::size_t>(n);
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) drop(errno_text());
    return 0;
  }

 protected:
  // Opens the link; returns an invalid Fd and sets `error` on failure. Sets `in_progress`
  // when a non-blocking connect still has to complete.
  virtual Fd open_link(std::string& error, bool& in_progress) = 0;
  virtual ssize_t send_or_write(std::span<const std::uint8_t> data) {
    return ::write(live_.get(), data.data(), data.size());
  }
  void attempt() {
    std::string error;
    bool in_progress = false;
    Fd fd = open_link(error, in_progress);
    if (!fd.valid()) {
      last_error_ = error;
      schedule_retry();
      return;
    }
    live_ = std::move(fd);
    connecting_ = in_progress;
    epoll_set(epoll_.get(), live_.get(), connecting_ ? EPOLLOUT : EPOLLIN, uri());
    if (!connecting_) backoff_.reset();
  }
  int live_fd() const { return live_.get(); }

 private:
  bool finish_connect() {
    int err = 0;
    socklen_t len = sizeof err;
    if (getsockopt(live_.get(), SOL_SOCKET, SO_ERROR, &err, &len) != 0) err = errno;
    if (err == EINPROGRESS || err == EALREADY) return false;
    if (err != 0) {
      errno = err;
      drop(errno_text());
      return false;
    }
    // Not yet writable means the handshake is still running.
    pollfd p{live_.get(), POLLOUT, 0};
    if (::poll(&p, 1, 0) <= 0) return false;
    connecting_ = false;
    backoff_.reset();
    epoll_set(epoll_.get(), live_.get(), EPOLLIN, uri());
    return true;
  }
  void drop(const std::string& why) {
    last_error_ = why;
    if (live_.valid()) epoll_remove(epoll_.get(), live_.get());
    live_.reset();
    connecting_ = false;
    schedule_retry();
  }
  void schedule_retry() { arm_timer(timer_.get(), backoff_.next_ns(), 0); }

  Fd epoll_;
  Fd timer_;
  Fd live_;
  bool connecting_ = false;
  hal::Backoff backoff_;
  std::string last_error_;
};

std::int64_t option_ms(const hal::Uri& uri, std::string_view key, std::int64_t fallback) {
  const auto v = uri.integer(key).value_or(fallback);
  if (v <= 0 || v > 600'000) {
    throw IoError(uri.problem("option " + std::string(key) + "=" + std::to_string(v) +
                              " must be 1..600000 ms"));
  }
  return v;
}

class SerialStream final : public ReconnectingStream {
 public:
  explicit SerialStream(const hal::Uri& uri)
      : ReconnectingStream(uri, option_ms(uri, "backoff_ms", 200),
                           option_ms(uri, "max_backoff_ms", 2000)),
        path_(uri.rest),
        speed_(baud_to_speed(uri.integer("baud").value_or(115200), uri.name())) {
    if (path_.empty()) throw IoError(uri.problem("expected serial:/dev/ttyXXX"));
    // The first open must succeed: a wrong path is a configuration error, not a dropout.
    std::string error;
    bool in_progress = false;
    Fd probe = open_link(error, in_progress);
    if (!probe.valid()) throw IoError(uri.problem(error));
    probe.reset();
    attempt();
  }
  std::string endpoint() const override { return path_; }

 protected:
  Fd open_link(std::string& error, bool& in_progress) override {
    in_progress = false;
    Fd fd(::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
    if (!fd.valid()) {
      error = "open " + path_ + ": " + errno_text();
      return fd;
    }
    try {
      configure_raw(fd.get(), speed_, uri());
    } catch (const IoError& e) {
      error = e.what();
      return Fd{};
    }
    return fd;
  }

 private:
  std::string path_;
  speed_t speed_;
};

class TcpClientStream final : public ReconnectingStream {
 public:
  explicit TcpClientStream(const hal::Uri& uri)
      : ReconnectingStream(uri, option_ms(uri, "backoff_ms", 100),
                           option_ms(uri, "max_backoff_ms", 5000)),
        target_(parse_host_port(uri.rest, uri.name())) {
    if (target_.host.empty()) target_.host = "127.0.0.1";
    if (target_.port == 0) throw IoError(uri.problem("tcp needs a port > 0"));
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_STREAM;
    addrinfo* found = nullptr;
    const int rc = getaddrinfo(target_.host.c_str(), nullptr, &hints, &found);
    if (rc != 0 || found == nullptr) {
      throw IoError(uri.problem("cannot resolve '" + target_.host + "': " + gai_strerror(rc)));
    }
    address_ = *reinterpret_cast<sockaddr_in*>(found->ai_addr);
    address_.sin_port = htons(target_.port);
    freeaddrinfo(found);
    attempt();
  }
  std::string endpoint() const override {
    return target_.host + ":" + std::to_string(target_.port);
  }

 protected:
  Fd open_link(std::string& error, bool& in_progress) override {
    Fd fd(::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
    if (!fd.valid()) {
      error = "socket: " + errno_text();
      return fd;
    }
    const int one = 1;
    setsockopt(fd.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    if (::connect(fd.get(), reinterpret_cast<const sockaddr*>(&address_), sizeof address_) == 0) {
      in_progress = false;
      return fd;
    }
    if (errno == EINPROGRESS) {
      in_progress = true;
      return fd;
    }
    error = "connect: " + errno_text();
    return Fd{};
  }
  ssize_t send_or_write(std::span<const std::uint8_t> data) override {
    return ::send(live_fd(), data.data(), data.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
  }

 private:
  HostPort target_;
  sockaddr_in address_{};
};

}  // namespace

std::unique_ptr<ByteStream> open_serial(const hal::Uri& uri) {
  return std::make_unique<SerialStream>(uri);
}

std::unique_ptr<ByteStream> open_tcp_client(const hal::Uri& uri) {
  return std::make_unique<TcpClientStream>(uri);
}

}  // namespace zeus::io::detail
