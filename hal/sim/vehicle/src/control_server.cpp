#include "zeus/sim_vehicle/control_server.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "zeus/hal/config_error.hpp"

namespace zeus::sim_vehicle {

ControlServer::ControlServer(const std::string& path) : path_(path) {
  if (path.size() >= sizeof(sockaddr_un::sun_path)) {
    throw zeus::hal::ConfigError("--control path too long (max 107 bytes): " + path);
  }
  fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw zeus::hal::ConfigError("socket(AF_UNIX): " + std::string(strerror(errno)));
  ::unlink(path.c_str());
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof(addr.sun_path) - 1);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 || ::listen(fd_, 8) != 0) {
    const std::string why = strerror(errno);
    ::close(fd_);
    throw zeus::hal::ConfigError("cannot listen on " + path + ": " + why);
  }
}

ControlServer::~ControlServer() {
  for (auto& c : clients_) ::close(c.fd);
  if (fd_ >= 0) ::close(fd_);
  ::unlink(path_.c_str());
}

void ControlServer::accept_clients() {
  for (;;) {
    const int c = ::accept4(fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (c < 0) return;
    clients_.push_back({c, {}});
  }
}

void ControlServer::serve(const std::function<std::string(const std::string& line)>& handle) {
  accept_clients();
  for (std::size_t i = 0; i < clients_.size();) {
    const bool alive = read_available(clients_[i].fd, clients_[i].buffer);
    answer_lines(clients_[i].buffer, clients_[i].fd, handle);
    if (!alive) {
      ::close(clients_[i].fd);
      clients_.erase(clients_.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
}

bool read_available(int fd, std::string& buffer) {
  char chunk[4096];
  for (;;) {
    const auto n = ::read(fd, chunk, sizeof(chunk));
    if (n > 0) {
      buffer.append(chunk, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0) return false;
    return errno == EAGAIN || errno == EINTR;
  }
}

void write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const auto n = ::write(fd, text.data() + done, text.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd p{fd, POLLOUT, 0};
      ::poll(&p, 1, 100);
    } else {
      return;  // client went away: nothing to tell it
    }
  }
}

void answer_lines(std::string& buffer, int reply_fd,
                  const std::function<std::string(const std::string& line)>& handle) {
  std::size_t pos;
  while ((pos = buffer.find('\n')) != std::string::npos) {
    const auto line = buffer.substr(0, pos);
    buffer.erase(0, pos + 1);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    write_all(reply_fd, handle(line) + "\n");
  }
  if (buffer.size() > 65536) buffer.clear();  // a line that long is garbage
}

}  // namespace zeus::sim_vehicle
