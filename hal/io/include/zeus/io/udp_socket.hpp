// Datagram UDP socket with kernel receive timestamps (SO_TIMESTAMPNS), for packet sensors
// such as Velodyne (data 2368, position 8308). Non-blocking; fd() is pollable.
#pragma once

#include <netinet/in.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace zeus::io {

struct UdpEndpoint {
  sockaddr_in address{};
  // "127.0.0.1:2368", ":2368" (any address). Throws IoError naming the text.
  static UdpEndpoint parse(std::string_view host_port);
  std::string to_string() const;
  std::uint16_t port() const;
};

struct Datagram {
  std::size_t size = 0;       // bytes copied into the caller's buffer
  bool truncated = false;     // datagram was larger than the buffer (rest discarded)
  std::int64_t stamp_ns = 0;  // kernel receive time, CLOCK_REALTIME ns since the epoch
  UdpEndpoint from;
};

struct UdpOptions {
  bool reuse_address = true;     // SO_REUSEADDR (several listeners on one bench port)
  int receive_buffer_bytes = 0;  // SO_RCVBUF when > 0 (bursty sensors need MBs)
  std::string multicast_group;   // joined on the loopback interface when set
};

class UdpSocket {
 public:
  // Binds to `local` ("127.0.0.1:2368", ":2368"; port 0 = kernel picks). Throws IoError.
  static UdpSocket bind(std::string_view local, const UdpOptions& options = {});
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket();

  int fd() const { return fd_; }
  UdpEndpoint local() const;

  // One datagram if one is queued (size 0 and from unset otherwise). Never blocks.
  bool receive(std::span<std::uint8_t> buffer, Datagram& out);
  // Up to out.size() datagrams in one syscall (recvmmsg); buffers[i] receives out[i].
  // Returns how many were received (0 when none is queued).
  std::size_t receive_many(std::span<std::span<std::uint8_t>> buffers, std::span<Datagram> out);
  // Waits up to timeout_ms for a datagram; true if one is queued.
  bool wait_readable(int timeout_ms) const;
  // Returns false if the kernel would block (send buffer full); throws IoError on errors.
  bool send_to(std::span<const std::uint8_t> data, const UdpEndpoint& to);

 private:
  UdpSocket(int fd, std::string name) : fd_(fd), name_(std::move(name)) {}
  int fd_ = -1;
  std::string name_;  // "udp:127.0.0.1:2368" for error messages
};

}  // namespace zeus::io
