// vbus:<name> — a userspace CAN bus between processes of one user on one machine.
//
// Each node listens on an AF_UNIX SOCK_SEQPACKET socket `<dir>/<node>.sock` and keeps one
// outgoing connection per peer; a frame is fanned out to every peer with a non-blocking send.
// Why SEQPACKET rather than one datagram socket per node: a datagram receive queue is capped at
// net.unix.max_dgram_qlen (10 on Debian) frames, far too few for a burst; a connection is
// bounded by its send buffer (~hundreds of frames), keeps each sender's order, and tells both
// ends at once when the other process dies. Peers are discovered by inotify on the directory;
// a node appears only after it listens (bound under a temporary name, then renamed).
#include <fmt/format.h>
#include <sys/epoll.h>
#include <sys/inotify.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "bus_base.hpp"
#include "unique_fd.hpp"
#include "vbus_wire.hpp"
#include "zeus/can/open_bus.hpp"
#include "zeus/hal/clock.hpp"

namespace zeus::can {
namespace {

using detail::bump;
using detail::UniqueFd;
using detail::WriteOutcome;
using Clock = std::chrono::steady_clock;

constexpr std::string_view kSuffix = ".sock";
constexpr int kListenBacklog = 128;
// Asked for per peer connection; the kernel caps it at net.core.wmem_max (x2 bookkeeping).
constexpr int kSendBufferBytes = 1 << 20;
constexpr auto kRetryConnectEvery = std::chrono::milliseconds(100);

std::string errno_text(int err) {
  return fmt::format("{} ({})", std::strerror(err), err);
}

bool is_node_socket(std::string_view file) {
  return file.size() > kSuffix.size() && file.front() != '.' &&
         file.substr(file.size() - kSuffix.size()) == kSuffix;
}

sockaddr_un unix_address(const std::string& path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, path.data(), path.size());
  return address;
}

// mkdir -p with mode 0700 for the parts we create; refuses a directory owned by someone else
// (another user could otherwise read or inject frames).
void make_private_directory(const std::string& uri, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    throw BusError(
        fmt::format("{}: cannot create the bus directory {}: {}", uri, dir.string(), ec.message()));
  }
  struct stat info {};
  if (::stat(dir.c_str(), &info) != 0 || !S_ISDIR(info.st_mode)) {
    throw BusError(fmt::format("{}: {} is not a directory", uri, dir.string()));
  }
  if (info.st_uid != ::getuid()) {
    throw BusError(
        fmt::format("{}: bus directory {} belongs to uid {}, not to us (uid {}); set "
                    "ZEUS_VBUS_DIR to a private directory",
                    uri, dir.string(), info.st_uid, ::getuid()));
  }
  ::chmod(dir.c_str(), 0700);
}

class VirtualBus final : public detail::BusBase {
 public:
  VirtualBus(std::string_view bus_name, const BusOptions& options)
      : BusBase(fmt::format("vbus:{}", bus_name), std::string(bus_name), options),
        dir_(vbus_directory(bus_name)) {
    make_private_directory(uri(), dir_);
    node_file_ = fmt::format("{}-{:08x}{}", ::getpid(), std::random_device{}(), kSuffix);
    const std::string final_path = path_of(node_file_);
    const std::string temp_path = path_of("." + node_file_ + ".tmp");
    if (final_path.size() >= sizeof(sockaddr_un::sun_path)) {
      throw BusError(
          fmt::format("{}: socket path {} is longer than {} bytes; use a shorter "
                      "ZEUS_VBUS_DIR or bus name",
                      uri(), final_path, sizeof(sockaddr_un::sun_path) - 1));
    }
    // Watch before appearing, so every node that appears later is seen (see header comment).
    inotify_ = UniqueFd(::inotify_init1(IN_NONBLOCK | IN_CLOEXEC));
    if (!inotify_ || ::inotify_add_watch(inotify_.get(), dir_.c_str(),
                                         IN_MOVED_TO | IN_CREATE | IN_DELETE | IN_MOVED_FROM) < 0) {
      throw BusError(
          fmt::format("{}: cannot watch {}: {}", uri(), dir_.string(), errno_text(errno)));
    }
    listener_ = UniqueFd(::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
    const sockaddr_un address = unix_address(temp_path);
    ::unlink(temp_path.c_str());
    if (!listener_ ||
        ::bind(listener_.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) < 0 ||
        ::listen(listener_.get(), kListenBacklog) < 0 ||
        ::rename(temp_path.c_str(), final_path.c_str()) < 0) {
      const int err = errno;
      ::unlink(temp_path.c_str());
      throw BusError(
          fmt::format("{}: cannot listen on {}: {}", uri(), final_path, errno_text(err)));
    }
    epoll_ = UniqueFd(::epoll_create1(EPOLL_CLOEXEC));
    if (!epoll_ || !watch(listener_.get())) {
      ::unlink(final_path.c_str());
      throw BusError(fmt::format("{}: epoll setup failed: {}", uri(), errno_text(errno)));
    }
    rescan();
  }

  ~VirtualBus() override { ::unlink(path_of(node_file_).c_str()); }

  std::optional<CanFrame> receive(std::chrono::nanoseconds timeout) override {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      while (next_ready_ < ready_count_) {
        const int fd = ready_[next_ready_].data.fd;
        const std::uint32_t events = ready_[next_ready_].events;
        ++next_ready_;
        if (fd == listener_.get()) {
          accept_all_pending();
        } else if (auto frame = read_from(fd, events)) {
          return frame;
        }
      }
      const auto left = deadline - Clock::now();
      const auto left_ns = std::max<std::int64_t>(
          0, std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
      const timespec wait{static_cast<time_t>(left_ns / 1'000'000'000),
                          static_cast<long>(left_ns % 1'000'000'000)};
      const int n = ::epoll_pwait2(epoll_.get(), ready_.data(), static_cast<int>(ready_.size()),
                                   &wait, nullptr);
      ready_count_ = n > 0 ? static_cast<std::size_t>(n) : 0;
      next_ready_ = 0;
      if (n < 0 && errno != EINTR) {
        set_error(fmt::format("{}: epoll_pwait2 failed: {}", uri(), errno_text(errno)));
        return std::nullopt;
      }
      if (n == 0 && left_ns == 0) return std::nullopt;
    }
  }

  void set_filters(std::span<const CanFilter> filters) override {
    filters_.assign(filters.begin(), filters.end());
    accept_all_ = false;
  }
  void accept_all() override {
    filters_.clear();
    accept_all_ = true;
  }
  int fd() const override { return epoll_.get(); }
  bool fd_capable() const override { return true; }

 protected:
  // Fan-out to every peer. A full peer (stopped, slow) loses this frame, counted; a dead peer
  // is dropped. Neither delays the others.
  WriteOutcome write_frame(const CanFrame& frame) override {
    refresh_peers();
    detail::VbusWire wire = detail::to_wire(frame);
    wire.sent_ns = hal::realtime_ns();
    for (auto it = peers_.begin(); it != peers_.end();) {
      const ssize_t sent =
          ::send(it->second.get(), &wire, sizeof wire, MSG_DONTWAIT | MSG_NOSIGNAL);
      if (sent == static_cast<ssize_t>(sizeof wire)) {
        ++it;
        continue;
      }
      const int err = sent < 0 ? errno : EIO;
      if (err == EAGAIN || err == ENOBUFS) {
        bump(counters_.peer_drops);
        ++it;
        continue;
      }
      // EPIPE/ECONNRESET: that process is gone. Its file is stale if nobody listens there.
      // Reconnecting tells which: refused = crashed (file pruned), else it was just restarted.
      const std::string file = it->first;
      it = peers_.erase(it);
      connect_peer(file);
    }
    return WriteOutcome::kWritten;
  }

 private:
  std::string path_of(const std::string& file) const { return (dir_ / file).string(); }

  bool watch(int fd) {
    epoll_event event{};
    event.events = EPOLLIN;
    event.data.fd = fd;
    return ::epoll_ctl(epoll_.get(), EPOLL_CTL_ADD, fd, &event) == 0;
  }

  void accept_all_pending() {
    for (;;) {
      UniqueFd connection(
          ::accept4(listener_.get(), nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC));
      if (!connection) return;
      if (watch(connection.get())) {
        const int fd = connection.get();
        inbound_.emplace(fd, std::move(connection));
      }
    }
  }

  void drop_inbound(int fd) {
    ::epoll_ctl(epoll_.get(), EPOLL_CTL_DEL, fd, nullptr);
    inbound_.erase(fd);
    // Later entries of ready_ may name this fd; skip them (the number may be reused).
    for (std::size_t i = next_ready_; i < ready_count_; ++i) {
      if (ready_[i].data.fd == fd) ready_[i].data.fd = -1;
    }
  }

  // The next frame from a peer connection that passes the filters; nullopt when it has none.
  std::optional<CanFrame> read_from(int fd, std::uint32_t events) {
    while (fd >= 0 && inbound_.find(fd) != inbound_.end()) {
      bool again = false;
      if (auto frame = read_one(fd, events, again)) return frame;
      if (!again) break;
    }
    return std::nullopt;
  }

  // One record; `again` says another read on this fd may succeed (this one was discarded).
  std::optional<CanFrame> read_one(int fd, std::uint32_t events, bool& again) {
    std::array<std::uint8_t, sizeof(detail::VbusWire) + 16> buffer;
    iovec iov{buffer.data(), buffer.size()};
    msghdr message{};
    message.msg_iov = &iov;
    message.msg_iovlen = 1;
    const ssize_t got = ::recvmsg(fd, &message, MSG_DONTWAIT);
    if (got == 0 || (got < 0 && errno != EAGAIN && errno != EINTR)) {
      drop_inbound(fd);  // the sender closed or crashed
      return std::nullopt;
    }
    if (got < 0) {
      if (events & (EPOLLHUP | EPOLLERR)) drop_inbound(fd);
      return std::nullopt;
    }
    auto frame = detail::from_wire(buffer.data(), static_cast<std::size_t>(got));
    again = true;
    if (!frame || (message.msg_flags & MSG_TRUNC)) {
      bump(counters_.rx_malformed);
      return std::nullopt;
    }
    if (frame->stamp_ns == 0) frame->stamp_ns = hal::realtime_ns();  // a sender that did not stamp
    if (frame->error) return on_error_frame(*frame) ? frame : std::nullopt;
    if (!accept_all_ && !passes(filters_, *frame)) {
      bump(counters_.rx_filtered);
      return std::nullopt;
    }
    bump(counters_.rx_frames);
    return frame;
  }

  // Connects to a peer's socket file; removes it when nobody listens there any more.
  void connect_peer(const std::string& file) {
    if (file == node_file_ || peers_.count(file) != 0) return;
    pending_.erase(file);
    const std::string path = path_of(file);
    UniqueFd connection(::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
    if (!connection) return;
    ::setsockopt(connection.get(), SOL_SOCKET, SO_SNDBUF, &kSendBufferBytes,
                 sizeof kSendBufferBytes);
    const sockaddr_un address = unix_address(path);
    if (::connect(connection.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) ==
        0) {
      peers_.emplace(file, std::move(connection));
      return;
    }
    if (errno == ECONNREFUSED) {
      if (::unlink(path.c_str()) == 0) bump(counters_.peers_pruned);  // crashed node's leftover
    } else if (errno == EAGAIN) {
      pending_.insert(file);  // its accept backlog is full: try again later
    }
  }

  void rescan() {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir_, ec)) {
      const std::string file = entry.path().filename().string();
      if (is_node_socket(file)) connect_peer(file);
    }
    last_retry_ = Clock::now();
  }

  // Applies directory changes since the last call (one non-blocking read when nothing changed).
  void refresh_peers() {
    alignas(inotify_event) std::array<char, 4096> buffer;
    bool overflow = false;
    for (;;) {
      const ssize_t got = ::read(inotify_.get(), buffer.data(), buffer.size());
      if (got <= 0) break;
      for (ssize_t offset = 0; offset < got;) {
        inotify_event event;
        std::memcpy(&event, buffer.data() + offset, sizeof event);
        const std::string file =
            event.len > 0 ? std::string(buffer.data() + offset + sizeof event) : "";
        offset += static_cast<ssize_t>(sizeof event + event.len);
        if (event.mask & IN_Q_OVERFLOW) overflow = true;
        if (!is_node_socket(file)) continue;
        if (event.mask & (IN_MOVED_TO | IN_CREATE)) {
          connect_peer(file);
        } else if (event.mask & (IN_DELETE | IN_MOVED_FROM)) {
          peers_.erase(file);
          pending_.erase(file);
        }
      }
    }
    if (overflow) rescan();
    if (!pending_.empty() && Clock::now() - last_retry_ > kRetryConnectEvery) {
      const std::set<std::string> retry = std::move(pending_);
      pending_.clear();
      for (const auto& file : retry) connect_peer(file);
      last_retry_ = Clock::now();
    }
  }

  std::filesystem::path dir_;
  std::string node_file_;
  UniqueFd inotify_;
  UniqueFd listener_;
  UniqueFd epoll_;
  // Sender side.
  std::map<std::string, UniqueFd> peers_;
  std::set<std::string> pending_;
  Clock::time_point last_retry_;
  // Receiver side.
  std::map<int, UniqueFd> inbound_;
  std::array<epoll_event, 32> ready_{};
  std::size_t ready_count_ = 0;
  std::size_t next_ready_ = 0;
  std::vector<CanFilter> filters_;
  bool accept_all_ = true;
};

}  // namespace

std::string vbus_directory(std::string_view bus_name) {
  std::filesystem::path base;
  if (const char* explicit_dir = std::getenv("ZEUS_VBUS_DIR"); explicit_dir && *explicit_dir) {
    base = explicit_dir;
  } else if (const char* runtime = std::getenv("XDG_RUNTIME_DIR"); runtime && *runtime) {
    base = std::filesystem::path(runtime) / "zeus-vbus";
  } else {
    base = fmt::format("/tmp/zeus-vbus-{}", ::getuid());
  }
  return (base / std::string(bus_name)).string();
}

std::unique_ptr<CanBus> open_vbus(std::string_view bus_name, const BusOptions& options) {
  const BusUri checked = parse_bus_uri(fmt::format("vbus:{}", bus_name));
  return std::make_unique<VirtualBus>(checked.target, options);
}

}  // namespace zeus::can
