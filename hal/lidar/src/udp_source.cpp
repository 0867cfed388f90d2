// Live Velodyne input: two UDP sockets (data and position) from hal/io, polled together.
#include <poll.h>

#include <array>
#include <span>

#include "source_factories.hpp"
#include "zeus/io/byte_stream.hpp"
#include "zeus/io/udp_socket.hpp"
#include "zeus/io/uri.hpp"

namespace zeus::lidar {
namespace {

class UdpPacketSource final : public PacketSource {
 public:
  UdpPacketSource(io::UdpSocket data, std::optional<io::UdpSocket> position, std::string name)
      : data_(std::move(data)), position_(std::move(position)), name_(std::move(name)) {}

  bool next(SourcePacket& out, int timeout_ms) override {
    if (try_receive(data_, PacketPort::kData, out)) return true;
    if (position_ && try_receive(*position_, PacketPort::kPosition, out)) return true;
    std::array<pollfd, 2> fds{};
    fds[0] = {data_.fd(), POLLIN, 0};
    nfds_t count = 1;
    if (position_) fds[count++] = {position_->fd(), POLLIN, 0};
    const int ready = ::poll(fds.data(), count, timeout_ms);
    if (ready < 0) {
      if (errno == EINTR) return false;
      throw SourceError(name_ + ": poll failed: " + std::strerror(errno));
    }
    if (ready == 0) return false;
    for (nfds_t i = 0; i < count; ++i)
      if (fds[i].revents & (POLLERR | POLLNVAL)) throw SourceError(name_ + ": socket error");
    if (try_receive(data_, PacketPort::kData, out)) return true;
    return position_ && try_receive(*position_, PacketPort::kPosition, out);
  }

  std::string describe() const override { return name_; }

 private:
  bool try_receive(io::UdpSocket& socket, PacketPort port, SourcePacket& out) {
    // One byte over the largest valid payload so oversize datagrams are seen, not cut.
    out.payload.resize(2048);
    io::Datagram datagram;
    try {
      if (!socket.receive(std::span<std::uint8_t>(out.payload), datagram)) return false;
    } catch (const io::IoError& e) {
      throw SourceError(name_ + ": " + e.what());
    }
    out.payload.resize(datagram.truncated ? out.payload.size() : datagram.size);
    out.port = port;
    out.receive_utc_ns = datagram.stamp_ns;
    return true;
  }

  io::UdpSocket data_;
  std::optional<io::UdpSocket> position_;
  std::string name_;
};

}  // namespace

std::unique_ptr<PacketSource> open_udp_source(const hal::Uri& uri) {
  const io::HostPort data = io::parse_host_port(uri.rest.empty() ? ":2368" : uri.rest, uri.name());
  const std::string host = data.host.empty() ? "" : data.host;
  io::UdpOptions options;
  options.receive_buffer_bytes = static_cast<int>(uri.integer("rcvbuf").value_or(4 * 1024 * 1024));
  io::UdpSocket data_socket = io::UdpSocket::bind(host + ":" + std::to_string(data.port), options);
  const std::int64_t position_port = uri.integer("position").value_or(8308);
  std::optional<io::UdpSocket> position_socket;
  if (position_port < 0 || position_port > 65535)
    throw SourceError(
        uri.problem("option position=" + std::to_string(position_port) + " is not a port"));
  if (position_port > 0)
    position_socket = io::UdpSocket::bind(host + ":" + std::to_string(position_port), options);
  return std::make_unique<UdpPacketSource>(std::move(data_socket), std::move(position_socket),
                                           uri.text);
}

}  // namespace zeus::lidar
