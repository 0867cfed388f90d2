#include "zeus/bench/sim_control.hpp"

#include <fmt/format.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace zeus::bench {

SimControl::~SimControl() {
  drop();
}

void SimControl::drop() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  buffer_.clear();
}

bool SimControl::connect() {
  if (fd_ >= 0) return true;
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path_.string().size() >= sizeof address.sun_path) {
    why_ = fmt::format("{}: path too long for a UNIX socket", path_.string());
    return false;
  }
  std::strncpy(address.sun_path, path_.c_str(), sizeof address.sun_path - 1);
  fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0 || ::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    why_ = fmt::format("cannot connect to {}: {}", path_.string(), std::strerror(errno));
    drop();
    return false;
  }
  return true;
}

std::optional<nlohmann::json> SimControl::request(const nlohmann::json& request,
                                                  std::chrono::milliseconds timeout) {
  if (!connect()) return std::nullopt;
  const std::string line = request.dump() + "\n";
  if (::send(fd_, line.data(), line.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(line.size())) {
    why_ = fmt::format("cannot send to {}: {}", path_.string(), std::strerror(errno));
    drop();
    return std::nullopt;
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
      auto reply = nlohmann::json::parse(buffer_.substr(0, nl), nullptr, false);
      buffer_.erase(0, nl + 1);
      if (reply.is_discarded()) {
        why_ = fmt::format("{} answered something that is not JSON", path_.string());
        return std::nullopt;
      }
      return reply;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    pollfd fd{fd_, POLLIN, 0};
    if (left.count() <= 0 || ::poll(&fd, 1, static_cast<int>(left.count())) <= 0) {
      why_ = fmt::format("no answer from {} within {} ms", path_.string(), timeout.count());
      drop();  // a late answer must not be taken for the next request's
      return std::nullopt;
    }
    char chunk[65536];
    const ssize_t n = ::read(fd_, chunk, sizeof chunk);
    if (n <= 0) {
      why_ = fmt::format("{} closed the connection", path_.string());
      drop();
      return std::nullopt;
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

}  // namespace zeus::bench
