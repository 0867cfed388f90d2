#include "zeus/sim_camera/mjpeg_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "zeus/hal/config_error.hpp"

namespace zeus::sim_camera {
namespace {

bool send_all(int fd, const void* data, std::size_t size) {
  const auto* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::send(fd, p, size, MSG_NOSIGNAL);
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

MjpegServer::MjpegServer(std::uint16_t port) {
  listener_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (listener_ < 0) throw hal::ConfigError(std::string("socket: ") + std::strerror(errno));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // bench safety: loopback only
  // Linux's SO_REUSEADDR only skips TIME_WAIT: a port another listener holds is still refused.
  const int one = 1;
  ::setsockopt(listener_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(listener_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      ::listen(listener_, 8) != 0) {
    const std::string why = std::strerror(errno);
    ::close(listener_);
    throw hal::ConfigError("127.0.0.1:" + std::to_string(port) + ": " + why);
  }
  socklen_t length = sizeof address;
  ::getsockname(listener_, reinterpret_cast<sockaddr*>(&address), &length);
  port_ = ntohs(address.sin_port);
}

MjpegServer::~MjpegServer() {
  for (int client : clients_) ::close(client);
  if (listener_ >= 0) ::close(listener_);
}

std::string MjpegServer::url() const {
  return "http://127.0.0.1:" + std::to_string(port_) + "/stream.mjpg";
}

int MjpegServer::accept_viewers(int timeout_ms) {
  int accepted = 0;
  pollfd fd{listener_, POLLIN, 0};
  if (::poll(&fd, 1, timeout_ms) <= 0) return 0;
  for (;;) {
    const int client = ::accept4(listener_, nullptr, nullptr, SOCK_CLOEXEC);
    if (client < 0) return accepted;
    timeval timeout{1, 0};  // a stuck viewer must not stall the others
    ::setsockopt(client, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
    char request[2048];
    (void)::recv(client, request, sizeof request, MSG_DONTWAIT);  // any GET serves the stream
    const std::string header =
        "HTTP/1.0 200 OK\r\nCache-Control: no-cache\r\nConnection: close\r\n"
        "Content-Type: multipart/x-mixed-replace; boundary=zeusframe\r\n\r\n";
    if (send_all(client, header.data(), header.size())) {
      clients_.push_back(client);
      ++accepted;
    } else {
      ::close(client);
    }
  }
}

void MjpegServer::send_frame(std::span<const std::uint8_t> jpeg) {
  const std::string part =
      "--zeusframe\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(jpeg.size()) +
      "\r\n\r\n";
  for (auto it = clients_.begin(); it != clients_.end();) {
    if (send_all(*it, part.data(), part.size()) && send_all(*it, jpeg.data(), jpeg.size()) &&
        send_all(*it, "\r\n", 2)) {
      ++it;
    } else {
      ::close(*it);
      it = clients_.erase(it);
    }
  }
}

}  // namespace zeus::sim_camera
