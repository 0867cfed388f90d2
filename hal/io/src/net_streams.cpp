// udp: (datagrams as a byte stream) and tcp-listen: (a server that fans writes out to every
// client, as a simulated device does).
#include <arpa/inet.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <vector>

#include "fd.hpp"
#include "streams.hpp"
#include "zeus/io/udp_socket.hpp"

namespace zeus::io::detail {
namespace {

class UdpStream final : public ByteStream {
 public:
  explicit UdpStream(const hal::Uri& uri)
      : ByteStream(uri.text), socket_(UdpSocket::bind(uri.rest)), buffer_(65536) {}

  int fd() const override { return socket_.fd(); }
  std::string endpoint() const override { return socket_.local().to_string(); }

  ReadResult read(std::span<std::uint8_t> out) override {
    if (pending_begin_ == pending_end_) {
      Datagram d;
      if (!socket_.receive(buffer_, d)) return {0, ReadStatus::kWouldBlock};
      pending_begin_ = 0;
      pending_end_ = d.size;
      if (d.size == 0) return {0, ReadStatus::kWouldBlock};
    }
    const std::size_t n = std::min(out.size(), pending_end_ - pending_begin_);
    std::copy_n(buffer_.begin() + static_cast<std::ptrdiff_t>(pending_begin_), n, out.begin());
    pending_begin_ += n;
    return {n, ReadStatus::kData};
  }

  // Replies go to whoever sent the last datagram (like a receiver answering its host).
  std::size_t write(std::span<const std::uint8_t>) override { return 0; }

 private:
  UdpSocket socket_;
  std::vector<std::uint8_t> buffer_;
  std::size_t pending_begin_ = 0;
  std::size_t pending_end_ = 0;
};

class TcpListenStream final : public ByteStream {
 public:
  explicit TcpListenStream(const hal::Uri& uri)
      : ByteStream(uri.text), epoll_(make_epoll(uri.text)) {
    const auto hp = parse_host_port(uri.rest, uri.name());
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(hp.port);
    const std::string host = hp.host.empty() || hp.host == "localhost" ? "127.0.0.1" : hp.host;
    if (inet_pton(AF_INET, host.c_str(), &addr.sin_addr) != 1) {
      throw IoError(uri.problem("host '" + host + "' is not an IPv4 address"));
    }
    listener_.reset(::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
    if (!listener_.valid()) throw IoError(uri.problem("socket: " + errno_text()));
    const int one = 1;
    setsockopt(listener_.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (::bind(listener_.get(), reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
        ::listen(listener_.get(), 8) != 0) {
      throw IoError(uri.problem("bind/listen: " + errno_text()));
    }
    socklen_t len = sizeof addr;
    getsockname(listener_.get(), reinterpret_cast<sockaddr*>(&addr), &len);
    endpoint_ = host + ":" + std::to_string(ntohs(addr.sin_port));
    epoll_set(epoll_.get(), listener_.get(), EPOLLIN, uri.text);
  }

  int fd() const override { return epoll_.get(); }
  std::string endpoint() const override { return endpoint_; }
  bool connected() const override { return !clients_.empty(); }
  std::size_t clients() const { return clients_.size(); }

  ReadResult read(std::span<std::uint8_t> out) override {
    accept_all();
    for (std::size_t i = 0; i < clients_.size();) {
      const ssize_t n = ::recv(clients_[i].get(), out.data(), out.size(), MSG_DONTWAIT);
      if (n > 0) return {static_cast<std::size_t>(n), ReadStatus::kData};
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
        ++i;
        continue;
      }
      remove_client(i);
    }
    return {0, ReadStatus::kWouldBlock};
  }

  std::size_t write(std::span<const std::uint8_t> data) override {
    accept_all();
    std::size_t accepted = 0;
    for (std::size_t i = 0; i < clients_.size();) {
      const ssize_t n =
          ::send(clients_[i].get(), data.data(), data.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
        remove_client(i);
        continue;
      }
      accepted = std::max(accepted, n > 0 ? static_cast<std::size_t>(n) : std::size_t{0});
      ++i;
    }
    return accepted;
  }

 private:
  void accept_all() {
    for (;;) {
      Fd client(::accept4(listener_.get(), nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC));
      if (!client.valid()) return;
      const int one = 1;
      setsockopt(client.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      epoll_set(epoll_.get(), client.get(), EPOLLIN, uri());
      clients_.push_back(std::move(client));
    }
  }
  void remove_client(std::size_t i) {
    epoll_remove(epoll_.get(), clients_[i].get());
    clients_.erase(clients_.begin() + static_cast<std::ptrdiff_t>(i));
  }

  Fd epoll_;
  Fd listener_;
  std::vector<Fd> clients_;
  std::string endpoint_;
};

}  // namespace

std::unique_ptr<ByteStream> open_udp(const hal::Uri& uri) {
  return std::make_unique<UdpStream>(uri);
}
std::unique_ptr<ByteStream> open_tcp_listen(const hal::Uri& uri) {
  return std::make_unique<TcpListenStream>(uri);
}

}  // namespace zeus::io::detail
