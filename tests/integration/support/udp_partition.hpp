// A network partition of one process on loopback: every UDP datagram to or from the ports it
// has bound (its DDS participant's discovery and data sockets) is dropped by an nftables table
// of its own, as a cut cable or a dead switch would, while the process itself runs on. The
// table is removed when the partition ends (heal() or the destructor), also on a failed test.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace zeus::itest {

class UdpPartition {
 public:
  // Empty when partitions can be made here (root, nft, nf_tables); else why not.
  static std::string unavailable();
  // The UDP ports `pid` has bound now (IPv4 and IPv6).
  static std::vector<std::uint16_t> bound_udp_ports(pid_t pid);

  // Cuts `pid` off; throws std::runtime_error naming the failed nft command.
  explicit UdpPartition(pid_t pid);
  ~UdpPartition();
  UdpPartition(const UdpPartition&) = delete;
  UdpPartition& operator=(const UdpPartition&) = delete;

  const std::vector<std::uint16_t>& ports() const { return ports_; }
  void heal();

 private:
  std::string table_;
  std::vector<std::uint16_t> ports_;
  bool active_ = false;
};

}  // namespace zeus::itest
