#include "zeus/interface/local_stop.hpp"

#include <fmt/format.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "zeus/interface/text.hpp"

namespace zeus::interface {

namespace {

constexpr std::size_t kMaxLine = 512;

using Clock = std::chrono::steady_clock;

int remaining_ms(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return left.count() > 0 ? static_cast<int>(left.count()) : 0;
}

// Waits for `events` on fd until the deadline; false on timeout or error.
bool wait_for(int fd, short events, Clock::time_point deadline) {
  for (;;) {
    pollfd p{fd, events, 0};
    const int n = ::poll(&p, 1, remaining_ms(deadline));
    if (n > 0) return true;
    if (n == 0 || errno != EINTR) return false;
  }
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::filesystem::path default_stop_socket(std::uint32_t domain) {
  const char* runtime = std::getenv("XDG_RUNTIME_DIR");
  const std::filesystem::path dir = runtime != nullptr && *runtime != '\0'
                                        ? std::filesystem::path(runtime) / "zeus"
                                        : std::filesystem::path("/run/zeusd");
  return dir / fmt::format("zeusd-{}.sock", domain);
}

std::optional<LocalVerb> local_verb(std::string_view word) {
  if (word == "estop") return LocalVerb::kEstop;
  if (word == "disengage") return LocalVerb::kDisengage;
  if (word == "reset") return LocalVerb::kReset;
  if (word == "id") return LocalVerb::kId;
  return std::nullopt;
}

const char* to_string(LocalVerb verb) {
  switch (verb) {
    case LocalVerb::kEstop:
      return "estop";
    case LocalVerb::kDisengage:
      return "disengage";
    case LocalVerb::kReset:
      return "reset";
    case LocalVerb::kId:
      return "id";
  }
  return "?";
}

std::string local_reply_line(bool accepted, std::string_view mode, std::string_view reason) {
  if (accepted) return fmt::format("accepted {}\n", mode);
  return fmt::format("refused {} {}\n", mode, printable(reason));
}

std::string local_id_line(std::string_view participant_id) {
  return fmt::format("id {}\n", participant_id);
}

std::string local_error_line(std::string_view message) {
  return fmt::format("error {}\n", printable(message));
}

LocalReply parse_local_reply(std::string_view line) {
  LocalReply r;
  const auto word_end = line.find(' ');
  const std::string_view word = line.substr(0, word_end);
  const std::string_view rest =
      word_end == std::string_view::npos ? std::string_view() : line.substr(word_end + 1);
  if (word == "accepted" && !rest.empty()) {
    r.answered = r.accepted = true;
    r.mode = std::string(rest);
  } else if (word == "refused" && !rest.empty()) {
    r.answered = true;
    const auto mode_end = rest.find(' ');
    r.mode = std::string(rest.substr(0, mode_end));
    if (mode_end != std::string_view::npos) r.reason = std::string(rest.substr(mode_end + 1));
  } else if (word == "id" && !rest.empty()) {
    r.answered = true;
    r.id = std::string(rest);
  } else if (word == "error") {
    r.error = std::string(rest);
  } else {
    r.error = "unexpected reply '" + printable(line, 80) + "'";
  }
  return r;
}

LocalReply local_request(const std::filesystem::path& socket, LocalVerb verb,
                         std::chrono::milliseconds timeout) {
  LocalReply failed;
  const auto deadline = Clock::now() + timeout;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::string path = socket.string();
  if (path.size() >= sizeof addr.sun_path) {
    failed.error = fmt::format("{}: path longer than {} bytes", path, sizeof addr.sun_path - 1);
    return failed;
  }
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  const Fd fd(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
  if (fd.get() < 0) {
    failed.error = fmt::format("socket: {}", std::strerror(errno));
    return failed;
  }
  // Non-blocking: a stopped zeusd's full backlog is an error now, not a wait (EAGAIN).
  if (::connect(fd.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    failed.error = fmt::format("{}: {}", path,
                               errno == EAGAIN ? "zeusd does not accept connections (backlog full)"
                                               : std::strerror(errno));
    return failed;
  }
  const std::string request = std::string(to_string(verb)) + "\n";
  std::size_t sent = 0;
  while (sent < request.size()) {
    if (!wait_for(fd.get(), POLLOUT, deadline)) {
      failed.error =
          fmt::format("{}: zeusd did not take the request within {} ms", path, timeout.count());
      return failed;
    }
    const ssize_t n = ::send(fd.get(), request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno != EAGAIN && errno != EINTR) {
      failed.error = fmt::format("{}: {}", path, std::strerror(errno));
      return failed;
    }
    if (n > 0) sent += static_cast<std::size_t>(n);
  }
  std::string line;
  for (;;) {
    if (!wait_for(fd.get(), POLLIN, deadline)) {
      failed.error = fmt::format("{}: no reply from zeusd within {} ms", path, timeout.count());
      return failed;
    }
    char buf[256];
    const ssize_t n = ::recv(fd.get(), buf, sizeof buf, 0);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (n <= 0) {
      failed.error = fmt::format("{}: zeusd closed the connection without a reply", path);
      return failed;
    }
    line.append(buf, static_cast<std::size_t>(n));
    if (const auto end = line.find('\n'); end != std::string::npos) {
      return parse_local_reply(std::string_view(line).substr(0, end));
    }
    if (line.size() > kMaxLine) {
      failed.error = fmt::format("{}: reply longer than {} bytes", path, kMaxLine);
      return failed;
    }
  }
}

}  // namespace zeus::interface
