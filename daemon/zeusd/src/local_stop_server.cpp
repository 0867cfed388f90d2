#include "zeus/daemon/local_stop_server.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "zeus/hal/config_error.hpp"
#include "zeus/interface/text.hpp"

namespace zeus::daemon {

namespace {

sockaddr_un address_of(const std::filesystem::path& path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::string text = path.string();
  if (text.empty() || text.size() >= sizeof addr.sun_path) {
    throw hal::ConfigError(
        fmt::format("'{}': a socket path must have 1 to {} bytes", text, sizeof addr.sun_path - 1));
  }
  std::memcpy(addr.sun_path, text.c_str(), text.size() + 1);
  return addr;
}

// Whether something accepts connections on `addr` (a live zeusd) or the file is stale.
bool someone_listens(const sockaddr_un& addr) {
  const UniqueFd probe(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
  if (!probe) return false;
  const int rc = ::connect(probe.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  return rc == 0 || errno == EAGAIN;  // EAGAIN: alive, its backlog is full
}

}  // namespace

LocalStopServer::LocalStopServer(std::filesystem::path path, std::function<void(int)> unwatch)
    : path_(std::move(path)), unwatch_(std::move(unwatch)) {
  const sockaddr_un addr = address_of(path_);
  std::error_code ec;
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path(), ec);
  if (ec) {
    throw hal::ConfigError(fmt::format("cannot create the directory '{}': {}",
                                       path_.parent_path().string(), ec.message()));
  }
  const auto status = std::filesystem::symlink_status(path_, ec);
  if (!ec && std::filesystem::exists(status)) {
    if (status.type() != std::filesystem::file_type::socket) {
      throw hal::ConfigError(fmt::format("'{}' exists and is not a socket", path_.string()));
    }
    if (someone_listens(addr)) {
      throw hal::ConfigError(fmt::format(
          "'{}': another process listens on it (another zeusd on this domain?)", path_.string()));
    }
    std::filesystem::remove(path_, ec);  // stale: left by a zeusd that died
  }
  listen_ = UniqueFd(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
  if (!listen_) throw hal::ConfigError(fmt::format("socket: {}", std::strerror(errno)));
  if (::bind(listen_.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    throw hal::ConfigError(
        fmt::format("cannot bind '{}': {}", path_.string(), std::strerror(errno)));
  }
  // Owner and group (zeusd's user and its operators) may connect, nobody else.
  if (::chmod(path_.c_str(), 0660) != 0 || ::listen(listen_.get(), 8) != 0) {
    const std::string why = std::strerror(errno);
    std::filesystem::remove(path_, ec);
    throw hal::ConfigError(fmt::format("cannot listen on '{}': {}", path_.string(), why));
  }
}

LocalStopServer::~LocalStopServer() {
  while (!connections_.empty()) close_connection(connections_.begin()->first);
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

std::vector<int> LocalStopServer::accept_connections() {
  std::vector<int> added;
  for (;;) {
    UniqueFd fd(::accept4(listen_.get(), nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK));
    if (!fd) break;  // EAGAIN: nothing more waits (or an error: try at the next wake-up)
    if (connections_.size() >= kMaxConnections) {
      // Full: drop the oldest that has not asked anything yet, else refuse this one.
      int idle = -1;
      std::uint64_t oldest = 0;
      for (const auto& [cfd, c] : connections_) {
        if (!c.asked && (idle < 0 || c.id < oldest)) {
          idle = cfd;
          oldest = c.id;
        }
      }
      if (idle < 0) {  // everyone is waiting for a step's answer
        const std::string busy = interface::local_error_line("busy: too many connections");
        (void)::send(fd.get(), busy.data(), busy.size(), MSG_NOSIGNAL);
        continue;
      }
      close_connection(idle);
    }
    Connection c;
    c.id = next_id_++;
    ucred cred{};
    socklen_t len = sizeof cred;
    if (::getsockopt(fd.get(), SOL_SOCKET, SO_PEERCRED, &cred, &len) == 0) {
      c.peer = LocalPeer{cred.pid, cred.uid, cred.gid};
    }
    const int raw = fd.get();
    c.fd = std::move(fd);
    connections_.emplace(raw, std::move(c));
    added.push_back(raw);
  }
  return added;
}

std::optional<LocalStopRequest> LocalStopServer::read(int fd) {
  const auto it = connections_.find(fd);
  if (it == connections_.end()) return std::nullopt;
  Connection& c = it->second;
  if (c.answered) {
    close_connection(fd);
    return std::nullopt;
  }
  char buf[kMaxLine + 1];
  const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return std::nullopt;
  if (n <= 0) {
    // Gone before asking: close. Asked and half-closed (`echo estop | nc -U`): stop watching
    // (an EOF stays readable) but keep it for answer().
    if (c.asked) {
      if (unwatch_) unwatch_(fd);
    } else {
      close_connection(fd);
    }
    return std::nullopt;
  }
  if (c.asked) return std::nullopt;  // one request per connection
  c.buffer.append(buf, static_cast<std::size_t>(n));
  const auto end = c.buffer.find('\n');
  if (end == std::string::npos) {
    if (c.buffer.size() > kMaxLine) {
      answer(c.id, interface::local_error_line("request line too long"));
      close_connection(fd);
    }
    return std::nullopt;
  }
  std::string word = c.buffer.substr(0, end);
  if (!word.empty() && word.back() == '\r') word.pop_back();
  const auto verb = interface::local_verb(word);
  if (!verb) {
    answer(c.id, interface::local_error_line(
                     fmt::format("unknown request '{}' (estop, disengage, reset, id)",
                                 interface::printable(word, 32))));
    return std::nullopt;
  }
  c.asked = true;
  return LocalStopRequest{c.id, c.peer, *verb};
}

void LocalStopServer::answer(std::uint64_t connection, const std::string& line) {
  for (auto& [fd, c] : connections_) {
    if (c.id != connection || c.answered) continue;
    // A short line into an empty socket buffer: written at once or not at all (the client
    // left); never waited for.
    (void)::send(fd, line.data(), line.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    ::shutdown(fd, SHUT_RDWR);
    c.answered = true;
    return;
  }
}

void LocalStopServer::reap() {
  for (auto it = connections_.begin(); it != connections_.end();) {
    const int fd = it->first;
    const bool answered = it->second.answered;
    ++it;  // close_connection erases fd's entry
    if (answered) close_connection(fd);
  }
}

void LocalStopServer::close_connection(int fd) {
  if (unwatch_) unwatch_(fd);
  connections_.erase(fd);  // UniqueFd closes it
}

}  // namespace zeus::daemon
