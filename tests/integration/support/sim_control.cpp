#include "sim_control.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>
#include <thread>

namespace zeus::itest {

SimControl::SimControl(const std::filesystem::path& socket_path,
                       std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, socket_path.c_str(), sizeof(addr.sun_path) - 1);
  while (true) {
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) return;
    ::close(fd_);
    fd_ = -1;
    if (std::chrono::steady_clock::now() > until) {
      throw std::runtime_error("cannot connect to simulator control " + socket_path.string());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

SimControl::~SimControl() {
  if (fd_ >= 0) ::close(fd_);
}

nlohmann::json SimControl::request(const nlohmann::json& request) {
  const std::string line = request.dump() + "\n";
  if (::send(fd_, line.data(), line.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(line.size())) {
    throw std::runtime_error("simulator control: send failed");
  }
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (buffer_.find('\n') == std::string::npos) {
    pollfd p{fd_, POLLIN, 0};
    ::poll(&p, 1, 100);
    char chunk[4096];
    const ssize_t n = ::recv(fd_, chunk, sizeof chunk, MSG_DONTWAIT);
    if (n > 0) buffer_.append(chunk, static_cast<std::size_t>(n));
    if (n == 0) throw std::runtime_error("simulator control: connection closed");
    if (std::chrono::steady_clock::now() > until) {
      throw std::runtime_error("simulator control: no reply to " + request.dump());
    }
  }
  const auto pos = buffer_.find('\n');
  const std::string reply = buffer_.substr(0, pos);
  buffer_.erase(0, pos + 1);
  return nlohmann::json::parse(reply);
}

nlohmann::json SimControl::state() {
  const auto reply = request({{"cmd", "state"}});
  if (!reply.value("ok", false)) throw std::runtime_error("state: " + reply.dump());
  return reply["state"];
}

}  // namespace zeus::itest
