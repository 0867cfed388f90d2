#include "udp_partition.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "zeus/testing/command.hpp"

namespace zeus::itest {
namespace {

constexpr const char* kNft = "/usr/sbin/nft";

void nft(const std::string& script) {
  const auto r =
      zeus::testing::run_command(fmt::format("{} -f - 2>&1 <<'EOF'\n{}\nEOF", kNft, script));
  if (r.status != 0) throw std::runtime_error("nft: " + r.out + " (script: " + script + ")");
}

// Socket inodes of `pid`'s open descriptors ("socket:[12345]").
std::set<std::string> socket_inodes(pid_t pid) {
  std::set<std::string> inodes;
  std::error_code ec;
  for (const auto& fd : std::filesystem::directory_iterator(fmt::format("/proc/{}/fd", pid), ec)) {
    const auto target = std::filesystem::read_symlink(fd.path(), ec).string();
    if (target.starts_with("socket:[")) inodes.insert(target.substr(8, target.size() - 9));
  }
  return inodes;
}

}  // namespace

std::string UdpPartition::unavailable() {
  if (::geteuid() != 0) return "needs root for nftables";
  if (::access(kNft, X_OK) != 0) return std::string(kNft) + " is not installed (nftables)";
  const std::string probe = fmt::format("zeus_probe_{}", ::getpid());
  const auto r = zeus::testing::run_command(
      fmt::format("{0} add table inet {1} 2>&1 && {0} delete table inet {1} 2>&1", kNft, probe));
  if (r.status != 0) return "nftables refused a table: " + r.out;
  return {};
}

std::vector<std::uint16_t> UdpPartition::bound_udp_ports(pid_t pid) {
  const auto inodes = socket_inodes(pid);
  std::set<std::uint16_t> ports;
  for (const char* table : {"udp", "udp6"}) {
    std::ifstream in(fmt::format("/proc/{}/net/{}", pid, table));
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
      // sl local_address rem_address st tx_queue:rx_queue tr:tm->when retrnsmt uid timeout inode
      std::istringstream fields(line);
      std::string sl, local, remote, state, queues, timer, retransmits, uid, timeout, inode;
      fields >> sl >> local >> remote >> state >> queues >> timer >> retransmits >> uid >>
          timeout >> inode;
      if (!inodes.contains(inode)) continue;
      const auto colon = local.rfind(':');
      if (colon == std::string::npos) continue;
      ports.insert(static_cast<std::uint16_t>(std::stoul(local.substr(colon + 1), nullptr, 16)));
    }
  }
  return {ports.begin(), ports.end()};
}

UdpPartition::UdpPartition(pid_t pid)
    : table_(fmt::format("zeus_partition_{}_{}", ::getpid(), pid)), ports_(bound_udp_ports(pid)) {
  if (ports_.empty()) throw std::runtime_error(fmt::format("process {} has no UDP socket", pid));
  std::string set;
  for (const auto port : ports_) set += (set.empty() ? "" : ", ") + std::to_string(port);
  // Loopback traffic passes the output hook once per datagram: dropping there cuts both ways.
  nft(
      fmt::format("table inet {0} {{\n"
                  "  chain out {{\n"
                  "    type filter hook output priority 0; policy accept;\n"
                  "    udp sport {{ {1} }} drop\n"
                  "    udp dport {{ {1} }} drop\n"
                  "  }}\n"
                  "}}",
                  table_, set));
  active_ = true;
}

void UdpPartition::heal() {
  if (!active_) return;
  active_ = false;
  nft("delete table inet " + table_);
}

UdpPartition::~UdpPartition() {
  try {
    heal();
  } catch (const std::exception&) {
    // Nothing more to do from a destructor; the table's name says whose it was.
  }
}

}  // namespace zeus::itest
