#include "zeus/io/udp_socket.hpp"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <utility>

#include "zeus/hal/clock.hpp"
#include "zeus/io/byte_stream.hpp"
#include "zeus/io/uri.hpp"

namespace zeus::io {
namespace {

std::string errno_text() {
  return std::strerror(errno);
}

std::int64_t stamp_from_cmsg(msghdr& msg) {
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    }
  }
  // Kernel gave no stamp (should not happen once SO_TIMESTAMPNS is on): take ours.
  return hal::realtime_ns();
}

constexpr std::size_t kControlBytes = CMSG_SPACE(sizeof(timespec)) + 64;

}  // namespace

UdpEndpoint UdpEndpoint::parse(std::string_view host_port) {
  const auto hp = parse_host_port(host_port, "'" + std::string(host_port) + "'");
  UdpEndpoint e;
  e.address.sin_family = AF_INET;
  e.address.sin_port = htons(hp.port);
  const std::string host = hp.host.empty() ? "0.0.0.0" : hp.host;
  const std::string resolved = host == "localhost" ? "127.0.0.1" : host;
  if (inet_pton(AF_INET, resolved.c_str(), &e.address.sin_addr) != 1) {
    throw IoError("'" + std::string(host_port) + "': host '" + host + "' is not an IPv4 address");
  }
  return e;
}

std::string UdpEndpoint::to_string() const {
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &address.sin_addr, text, sizeof text);
  return std::string(text) + ":" + std::to_string(port());
}

std::uint16_t UdpEndpoint::port() const {
  return ntohs(address.sin_port);
}

UdpSocket UdpSocket::bind(std::string_view local, const UdpOptions& options) {
  const std::string name = "udp:" + std::string(local);
  const auto endpoint = UdpEndpoint::parse(local);
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw IoError(name + ": socket: " + errno_text());
  UdpSocket sock(fd, name);
  const int one = 1;
  if (options.reuse_address) setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) != 0) {
    throw IoError(name + ": SO_TIMESTAMPNS: " + errno_text());
  }
  if (options.receive_buffer_bytes > 0) {
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes,
               sizeof options.receive_buffer_bytes);
  }
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&endpoint.address), sizeof endpoint.address) !=
      0) {
    throw IoError(name + ": bind: " + errno_text());
  }
  if (!options.multicast_group.empty()) {
    ip_mreq req{};
    if (inet_pton(AF_INET, options.multicast_group.c_str(), &req.imr_multiaddr) != 1) {
      throw IoError(name + ": multicast group '" + options.multicast_group + "' is not IPv4");
    }
    req.imr_interface.s_addr = htonl(INADDR_LOOPBACK);
    if (setsockopt(fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &req, sizeof req) != 0) {
      throw IoError(name + ": join " + options.multicast_group + ": " + errno_text());
    }
  }
  return sock;
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), name_(std::move(other.name_)) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    name_ = std::move(other.name_);
  }
  return *this;
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

UdpEndpoint UdpSocket::local() const {
  UdpEndpoint e;
  socklen_t len = sizeof e.address;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&e.address), &len);
  return e;
}

bool UdpSocket::receive(std::span<std::uint8_t> buffer, Datagram& out) {
  out = Datagram{};
  iovec iov{buffer.data(), buffer.size()};
  alignas(cmsghdr) char control[kControlBytes];
  msghdr msg{};
  msg.msg_name = &out.from.address;
  msg.msg_namelen = sizeof out.from.address;
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_TRUNC);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return false;
    throw IoError(name_ + ": recvmsg: " + errno_text());
  }
  out.truncated = static_cast<std::size_t>(n) > buffer.size() || (msg.msg_flags & MSG_TRUNC);
  out.size = std::min(static_cast<std::size_t>(n), buffer.size());
  out.stamp_ns = stamp_from_cmsg(msg);
  return true;
}

std::size_t UdpSocket::receive_many(std::span<std::span<std::uint8_t>> buffers,
                                    std::span<Datagram> out) {
  constexpr std::size_t kMaxBatch = 64;
  const std::size_t count = std::min({buffers.size(), out.size(), kMaxBatch});
  if (count == 0) return 0;
  mmsghdr msgs[kMaxBatch];
  iovec iovs[kMaxBatch];
  alignas(cmsghdr) char controls[kMaxBatch][kControlBytes];
  for (std::size_t i = 0; i < count; ++i) {
    out[i] = Datagram{};
    iovs[i] = iovec{buffers[i].data(), buffers[i].size()};
    msgs[i] = mmsghdr{};
    msgs[i].msg_hdr.msg_name = &out[i].from.address;
    msgs[i].msg_hdr.msg_namelen = sizeof out[i].from.address;
    msgs[i].msg_hdr.msg_iov = &iovs[i];
    msgs[i].msg_hdr.msg_iovlen = 1;
    msgs[i].msg_hdr.msg_control = controls[i];
    msgs[i].msg_hdr.msg_controllen = kControlBytes;
  }
  const int n = ::recvmmsg(fd_, msgs, static_cast<unsigned>(count), MSG_DONTWAIT, nullptr);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return 0;
    throw IoError(name_ + ": recvmmsg: " + errno_text());
  }
  for (int i = 0; i < n; ++i) {
    const auto got = static_cast<std::size_t>(msgs[i].msg_len);
    out[i].truncated = (msgs[i].msg_hdr.msg_flags & MSG_TRUNC) != 0;
    out[i].size = std::min(got, buffers[i].size());
    out[i].stamp_ns = stamp_from_cmsg(msgs[i].msg_hdr);
  }
  return static_cast<std::size_t>(n);
}

bool UdpSocket::wait_readable(int timeout_ms) const {
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN);
}

bool UdpSocket::send_to(std::span<const std::uint8_t> data, const UdpEndpoint& to) {
  const ssize_t n = ::sendto(fd_, data.data(), data.size(), MSG_DONTWAIT,
                             reinterpret_cast<const sockaddr*>(&to.address), sizeof to.address);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) return false;
    throw IoError(name_ + ": sendto " + to.to_string() + ": " + errno_text());
  }
  return true;
}

}  // namespace zeus::io
