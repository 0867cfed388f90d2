#include "zeus/bench/resources.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <sched.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace zeus::bench {

namespace {

constexpr unsigned kMaxParticipantIndex = 119;  // zeus's loopback configuration

int open_socket(Proto proto) {
  const int fd =
      ::socket(AF_INET, (proto == Proto::kTcp ? SOCK_STREAM : SOCK_DGRAM) | SOCK_CLOEXEC, 0);
  if (fd < 0) throw ResourceError(fmt::format("socket: {}", std::strerror(errno)));
  return fd;
}

bool bind_to(int fd, in_addr_t address, std::uint16_t port) {
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr.s_addr = address;
  sa.sin_port = htons(port);
  return ::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa) == 0;
}

}  // namespace

std::uint16_t free_port(Proto proto) {
  const int fd = open_socket(proto);
  if (!bind_to(fd, htonl(INADDR_LOOPBACK), 0)) {
    const int e = errno;
    ::close(fd);
    throw ResourceError(fmt::format("bind 127.0.0.1:0: {}", std::strerror(e)));
  }
  sockaddr_in sa{};
  socklen_t len = sizeof sa;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&sa), &len);
  ::close(fd);
  return ntohs(sa.sin_port);
}

bool port_taken(Proto proto, std::uint16_t port) {
  // Binding the wildcard fails when anyone holds the port on any local address.
  const int fd = open_socket(proto);
  const bool ok = bind_to(fd, htonl(INADDR_ANY), port);
  const int e = errno;
  ::close(fd);
  return !ok && e == EADDRINUSE;
}

std::optional<std::string> domain_in_use(std::uint32_t domain) {
  for (unsigned index = 0; index <= kMaxParticipantIndex; ++index) {
    const auto port = static_cast<std::uint16_t>(7410 + 250 * domain + 2 * index);
    if (port_taken(Proto::kUdp, port))
      return fmt::format("UDP port {} (its discovery port for participant index {}) is bound", port,
                         index);
  }
  return std::nullopt;
}

bool realtime_permitted() {
  const pid_t pid = ::fork();
  if (pid == 0) {
    sched_param param{};
    param.sched_priority = 1;
    // zeusd at realtime_priority also locks its memory: both must be allowed.
    const bool fifo = ::sched_setscheduler(0, SCHED_FIFO, &param) == 0;
    ::_exit(fifo && ::mlockall(MCL_CURRENT | MCL_FUTURE) == 0 ? 0 : 1);
  }
  int status = 0;
  return pid > 0 && ::waitpid(pid, &status, 0) == pid && WIFEXITED(status) &&
         WEXITSTATUS(status) == 0;
}

DomainLease::DomainLease(std::optional<std::uint32_t> wanted) {
  std::string why;
  if (wanted) {
    if (!try_take(*wanted, why))
      throw ResourceError(fmt::format(
          "DDS domain {} is in use on this host: {}; a client there could command another "
          "bench's zeusd. Stop that one, or leave --domain/ZEUS_DDS_DOMAIN unset to pick a free "
          "one",
          *wanted, why));
    return;
  }
  std::vector<std::uint32_t> candidates;
  for (std::uint32_t d = 0; d <= 9; ++d) candidates.push_back(d);
  for (std::uint32_t d = 230; d <= 232; ++d) candidates.push_back(d);
  std::string reasons;
  for (const auto d : candidates) {
    if (try_take(d, why)) return;
    reasons += fmt::format("\n  domain {}: {}", d, why);
  }
  throw ResourceError("no free DDS domain for the bench (0..9, 230..232):" + reasons);
}

bool DomainLease::try_take(std::uint32_t domain, std::string& why) {
  const std::string path = fmt::format("/tmp/zeus-bench-dds-domain-{}.lock", domain);
  const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
  if (fd < 0) {
    why = fmt::format("cannot open {}: {}", path, std::strerror(errno));
    return false;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    why = fmt::format("another bench holds {}", path);
    return false;
  }
  if (const auto busy = domain_in_use(domain)) {
    ::close(fd);
    why = *busy + " (a zeus process or another DDS participant is on it)";
    return false;
  }
  fd_ = fd;
  id_ = domain;
  return true;
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace zeus::bench
