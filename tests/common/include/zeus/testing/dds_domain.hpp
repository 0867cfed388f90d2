// A DDS domain id reserved for one test process. Tests run in parallel (ctest -j) and each
// starts its own zeusd or link peer; two of them on one domain answer each other's clients
// (a reply "zeusd is shutting down" from another test's daemon). Choosing by pid alone
// collides whenever two pids differ by a multiple of the range, so a lock file per domain
// makes the choice exclusive: flock is released by the kernel when the process ends, even on
// SIGKILL, so a crashed test never leaks its domain.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>

namespace zeus::testing {

class DdsDomainLease {
 public:
  // Domains 10..229 (Cyclone accepts 0..232; 0 is the bench's default, 1..9 are left to users).
  static constexpr std::uint32_t kFirst = 10, kLast = 229;

  DdsDomainLease() {
    const std::uint32_t count = kLast - kFirst + 1;
    const auto start = static_cast<std::uint32_t>(::getpid()) % count;  // spread the search
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < until) {
      for (std::uint32_t i = 0; i < count; ++i) {
        const std::uint32_t domain = kFirst + (start + i) % count;
        const std::string path = "/tmp/zeus-test-dds-domain-" + std::to_string(domain) + ".lock";
        const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
        if (fd < 0) continue;
        if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
          fd_ = fd;
          id_ = domain;
          return;
        }
        ::close(fd);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    throw std::runtime_error("no free DDS domain in 10..229 within 60 s");
  }
  ~DdsDomainLease() {
    if (fd_ >= 0) ::close(fd_);
  }
  DdsDomainLease(const DdsDomainLease&) = delete;
  DdsDomainLease& operator=(const DdsDomainLease&) = delete;

  std::uint32_t id() const { return id_; }

 private:
  int fd_ = -1;
  std::uint32_t id_ = 0;
};

}  // namespace zeus::testing
