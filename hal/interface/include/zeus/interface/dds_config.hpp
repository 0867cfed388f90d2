// Which Cyclone DDS domain and configuration a zeus process joins.
//
// Unless the user points CYCLONEDDS_URI somewhere, zeus applies its own loopback-only
// configuration: interface `lo`, no multicast, unicast discovery to 127.0.0.1, socket buffers
// for 2 MB clouds and 7 MB images (as large as net.core.rmem_max/wmem_max allow; never a
// start-up failure when the kernel caps them). Cyclone is never left to pick eth0 or to multicast
// by itself.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "zeus/hal/config_error.hpp"

namespace zeus::interface {

class DdsError : public hal::ConfigError {
 public:
  DdsError(std::string_view what, dds_return_t code);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

struct DdsConfig {
  // DDS domain id (0..230). Processes only see each other within one domain; tests pick a
  // unique one per process so parallel runs don't cross-talk. ZEUS_DDS_DOMAIN overrides 0.
  std::uint32_t domain_id = 0;
  // Full Cyclone XML. Empty = loopback_config_xml(), unless CYCLONEDDS_URI is set, in which
  // case Cyclone reads that and this is ignored.
  std::string config_xml;
  // DDS Security: an identity directory (zeus/interface/security.hpp; `zeusctl keys issue`).
  // Empty = an unsecured participant, which a secured domain neither sees nor lets in.
  std::string identity;
};

// Without multicast, discovery is unicast to each peer address at the ports of participant
// indices 0..max: every process on a host takes the first free index of its domain (Cyclone
// uses one index per process and domain, however many participants the process creates), and
// one beyond max fails ("Failed to find a free participant index"). 119 is the most the
// standard port mapping holds: the ports of index 120 would be the next domain's (250 ports
// per domain, 2 per index, from offset 10), so with 119 a host runs 120 zeus processes per
// domain and domains never cross. It costs one SPDP datagram per index and peer per
// announcement, on loopback.
inline constexpr unsigned kMaxParticipantIndex = 119;

// The default: loopback only.
std::string loopback_config_xml(unsigned max_participant_index = kMaxParticipantIndex);

// Two hosts: bind to `interface` (e.g. "eth1", "veth-zeus0") and discover the given peer
// addresses by unicast only (no multicast anywhere).
std::string two_host_config_xml(std::string_view interface, const std::vector<std::string>& peers,
                                unsigned max_participant_index = kMaxParticipantIndex);

// The domain from ZEUS_DDS_DOMAIN, else `fallback`. Throws std::invalid_argument on garbage.
std::uint32_t domain_from_env(std::uint32_t fallback = 0);

// The identity directory from ZEUS_IDENTITY ("" when unset): a client's default.
std::string identity_from_env();

// Creates a participant on config.domain_id with the configuration chosen as above. The first
// participant of a domain in a process fixes its configuration (a Cyclone rule); later ones
// share it. The first call in a process also keeps glibc's heap for multi-MB samples
// (mallopt M_MMAP_THRESHOLD 32 MiB, M_TRIM_THRESHOLD 256 MiB) unless GLIBC_TUNABLES sets
// glibc.malloc.* itself: without it every cloud or image page-faults its buffers in afresh.
// With config.identity the identity is checked first (SecurityError naming the cause) and
// the participant carries the DDS Security properties; when Cyclone still refuses it, the
// DdsError says what Cyclone logged. Throws DdsError.
dds_entity_t create_participant(const DdsConfig& config);

// Whether CYCLONEDDS_URI is set (so zeus's default configuration is not applied).
bool user_config_present();

}  // namespace zeus::interface
