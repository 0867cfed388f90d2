// What a bench takes from the machine and must not share with another bench: TCP/UDP ports on
// 127.0.0.1 and a DDS domain.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "zeus/hal/config_error.hpp"

namespace zeus::bench {

// A port or domain the machine cannot give this bench; what() says which and who has it.
class ResourceError : public hal::ConfigError {
 public:
  using hal::ConfigError::ConfigError;
};

enum class Proto { kTcp, kUdp };

// A port the kernel had free on 127.0.0.1 just now (bind to port 0, read it back, close).
std::uint16_t free_port(Proto proto);
// Whether something is bound to `port` on 127.0.0.1 (or the wildcard address).
bool port_taken(Proto proto, std::uint16_t port);

// Whether a DDS participant of `domain` lives on this host: Cyclone's unicast discovery ports
// for that domain (7410 + 250 * domain + 2 * index, index 0..119 under zeus's loopback
// configuration) are bound by whoever joined it. Returns a description ("port 7660 bound")
// or nullopt.
std::optional<std::string> domain_in_use(std::uint32_t domain);

// Whether this process may run threads at SCHED_FIFO and lock its memory (tried in a
// short-lived child), as zeusd's control.realtime_priority does.
bool realtime_permitted();

// A DDS domain this bench holds: a flock on /tmp/zeus-bench-dds-domain-N.lock for as long as
// the object lives (the kernel drops it when the process dies, even by SIGKILL), taken only
// where no other participant is on the domain either.
class DomainLease {
 public:
  // `wanted`: that domain, or a ResourceError saying who has it; nullopt: the first free of
  // 0..9 (0 first, so a lone bench keeps zeusctl's default), then 230..232.
  explicit DomainLease(std::optional<std::uint32_t> wanted);
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  std::uint32_t id() const { return id_; }

 private:
  bool try_take(std::uint32_t domain, std::string& why);
  int fd_ = -1;
  std::uint32_t id_ = 0;
};

}  // namespace zeus::bench
