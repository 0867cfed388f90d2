// socketcan:<if> — a raw AF_CAN socket, non-blocking, with kernel timestamps and error frames.
#include <fmt/format.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "bus_base.hpp"
#include "socketcan_codec.hpp"
#include "unique_fd.hpp"
#include "zeus/can/open_bus.hpp"

namespace zeus::can {
namespace {

using detail::bump;
using detail::UniqueFd;
using detail::WriteOutcome;

std::string errno_text(int err) {
  return fmt::format("{} ({})", std::strerror(err), err);
}

class SocketCanBus final : public detail::BusBase {
 public:
  SocketCanBus(std::string_view interface, const BusOptions& options)
      : BusBase(fmt::format("socketcan:{}", interface), std::string(interface), options) {
    const std::string& ifname = name();
    socket_ = UniqueFd(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
    if (!socket_) {
      const int err = errno;
      throw BusError(
          fmt::format("{}: cannot create a CAN_RAW socket: {}{}", uri(), errno_text(err),
                      err == EAFNOSUPPORT || err == EPROTONOSUPPORT
                          ? " — this kernel has no SocketCAN (modprobe can-raw), or use vbus:<name>"
                          : ""));
    }
    ifreq request{};
    std::memcpy(request.ifr_name, ifname.data(), ifname.size());
    if (::ioctl(socket_.get(), SIOCGIFINDEX, &request) < 0) {
      throw BusError(
          fmt::format("{}: no network interface '{}' ({}); create it with `ip link add "
                      "dev {} type vcan` or check the name",
                      uri(), ifname, errno_text(errno), ifname));
    }
    const int ifindex = request.ifr_ifindex;
    if (::ioctl(socket_.get(), SIOCGIFHWADDR, &request) == 0 &&
        request.ifr_hwaddr.sa_family != ARPHRD_CAN) {
      throw BusError(fmt::format("{}: interface '{}' is not a CAN interface (link type {})", uri(),
                                 ifname, request.ifr_hwaddr.sa_family));
    }
    if (::ioctl(socket_.get(), SIOCGIFMTU, &request) == 0) {
      fd_capable_ = request.ifr_mtu == CANFD_MTU;
    }
    const int on = 1;
    if (fd_capable_)
      set_option(SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on, "CAN_RAW_FD_FRAMES");
    const can_err_mask_t all_errors = CAN_ERR_MASK;
    set_option(SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &all_errors, sizeof all_errors,
               "CAN_RAW_ERR_FILTER");
    set_option(SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on, "SO_TIMESTAMPNS");
    set_option(SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on, "SO_RXQ_OVFL");
    sockaddr_can address{};
    address.can_family = AF_CAN;
    address.can_ifindex = ifindex;
    if (::bind(socket_.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) < 0) {
      throw BusError(fmt::format("{}: bind failed: {}", uri(), errno_text(errno)));
    }
  }

  std::optional<CanFrame> receive(std::chrono::nanoseconds timeout) override {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (auto frame = read_one()) return frame;
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds::zero()) return std::nullopt;
      const auto left_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
      const timespec wait{static_cast<time_t>(left_ns / 1'000'000'000),
                          static_cast<long>(left_ns % 1'000'000'000)};
      pollfd pfd{socket_.get(), POLLIN, 0};
      if (::ppoll(&pfd, 1, &wait, nullptr) < 0 && errno != EINTR) {
        set_error(fmt::format("{}: poll failed: {}", uri(), errno_text(errno)));
        return std::nullopt;
      }
    }
  }

  void set_filters(std::span<const CanFilter> filters) override {
    std::vector<can_filter> kernel(filters.size());
    for (std::size_t i = 0; i < filters.size(); ++i) {
      kernel[i].can_id = filters[i].id | (filters[i].invert ? CAN_INV_FILTER : 0U);
      kernel[i].can_mask = filters[i].mask;
    }
    // Zero entries (a null pointer) is how the kernel spells "receive nothing".
    set_option(SOL_CAN_RAW, CAN_RAW_FILTER, kernel.empty() ? nullptr : kernel.data(),
               static_cast<socklen_t>(kernel.size() * sizeof(can_filter)), "CAN_RAW_FILTER");
  }

  void accept_all() override {
    const can_filter all{0, 0};
    set_option(SOL_CAN_RAW, CAN_RAW_FILTER, &all, sizeof all, "CAN_RAW_FILTER");
  }

  int fd() const override { return socket_.get(); }
  bool fd_capable() const override { return fd_capable_; }

 protected:
  WriteOutcome write_frame(const CanFrame& frame) override {
    canfd_frame kernel;
    const std::size_t size = detail::to_kernel(frame, kernel);
    const ssize_t written = ::send(socket_.get(), &kernel, size, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (written == static_cast<ssize_t>(size)) return WriteOutcome::kWritten;
    const int err = written < 0 ? errno : EIO;
    // ENOBUFS: the interface queue (qdisc) is full; EAGAIN: the socket send buffer is.
    if (err == ENOBUFS || err == EAGAIN) return WriteOutcome::kFull;
    set_error(fmt::format("{}: send failed: {}{}", uri(), errno_text(err),
                          err == ENETDOWN ? " — interface down or controller bus-off" : ""));
    return WriteOutcome::kFailed;
  }

 private:
  void set_option(int level, int option, const void* value, socklen_t size, const char* what) {
    if (::setsockopt(socket_.get(), level, option, value, size) < 0) {
      throw BusError(fmt::format("{}: setsockopt {} failed: {}", uri(), what, errno_text(errno)));
    }
  }

  // One frame from the socket if one is waiting; error frames are consumed here.
  std::optional<CanFrame> read_one() {
    for (;;) {
      canfd_frame kernel;
      iovec iov{&kernel, sizeof kernel};
      alignas(
          cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
      msghdr message{};
      message.msg_iov = &iov;
      message.msg_iovlen = 1;
      message.msg_control = control;
      message.msg_controllen = sizeof control;
      const ssize_t got = ::recvmsg(socket_.get(), &message, MSG_DONTWAIT);
      if (got < 0) {
        if (errno != EAGAIN && errno != EINTR) {
          set_error(fmt::format("{}: receive failed: {}", uri(), errno_text(errno)));
        }
        return std::nullopt;
      }
      auto frame = detail::from_kernel(kernel, static_cast<std::size_t>(got));
      if (!frame) {
        bump(counters_.rx_malformed);
        continue;
      }
      read_control(message, *frame);
      if (frame->error) {
        if (on_error_frame(*frame)) return frame;
        continue;
      }
      bump(counters_.rx_frames);
      return frame;
    }
  }

  void read_control(msghdr& message, CanFrame& frame) {
    for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec stamp;
        std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
        frame.stamp_ns = static_cast<std::int64_t>(stamp.tv_sec) * 1'000'000'000 + stamp.tv_nsec;
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t dropped;  // cumulative count of frames the kernel dropped for this socket
        std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
        counters_.rx_dropped.store(dropped, std::memory_order_relaxed);
      }
    }
  }

  UniqueFd socket_;
  bool fd_capable_ = false;
};

}  // namespace

std::unique_ptr<CanBus> open_socketcan(std::string_view interface, const BusOptions& options) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    throw BusError(fmt::format("socketcan:{}: interface name must be 1..{} characters", interface,
                               IFNAMSIZ - 1));
  }
  return std::make_unique<SocketCanBus>(interface, options);
}

}  // namespace zeus::can
