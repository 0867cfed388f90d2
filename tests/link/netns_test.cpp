// Two hosts: the daemon side and a client in two network namespaces joined by a veth pair
// created here. Works across the link; link down -> liveliness lost -> the daemon side reports
// it and (as zeusd would) stops the car. Needs root and `ip netns`; skipped otherwise.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <string>

#include "process.hpp"

namespace zeus::link::test {
namespace {

using namespace std::chrono_literals;

const char* kIp = "/usr/sbin/ip";

bool sh(const std::vector<std::string>& argv) {
  return run(argv, {}, 10s).status == 0;
}

// Namespaces and veth named after our pid, removed in the destructor even if a test fails.
class TwoHosts {
 public:
  TwoHosts() {
    const std::string id = std::to_string(getpid() % 100000);
    ns_a = "zlinka" + id;
    ns_b = "zlinkb" + id;
    if_a = "zla" + id;  // interface names: at most 15 characters
    if_b = "zlb" + id;
    const int subnet = static_cast<int>(getpid() % 250);
    ip_a = "10.213." + std::to_string(subnet) + ".1";
    ip_b = "10.213." + std::to_string(subnet) + ".2";
    ok = sh({kIp, "netns", "add", ns_a}) && sh({kIp, "netns", "add", ns_b}) &&
         sh({kIp, "link", "add", if_a, "type", "veth", "peer", "name", if_b}) &&
         sh({kIp, "link", "set", if_a, "netns", ns_a}) &&
         sh({kIp, "link", "set", if_b, "netns", ns_b}) &&
         sh({kIp, "-n", ns_a, "addr", "add", ip_a + "/24", "dev", if_a}) &&
         sh({kIp, "-n", ns_b, "addr", "add", ip_b + "/24", "dev", if_b}) &&
         sh({kIp, "-n", ns_a, "link", "set", if_a, "up"}) &&
         sh({kIp, "-n", ns_b, "link", "set", if_b, "up"}) &&
         sh({kIp, "-n", ns_a, "link", "set", "lo", "up"}) &&
         sh({kIp, "-n", ns_b, "link", "set", "lo", "up"});
  }
  ~TwoHosts() {
    // Deleting a namespace deletes the veth end inside it (and so its peer).
    sh({kIp, "netns", "del", ns_a});
    sh({kIp, "netns", "del", ns_b});
  }
  std::string ns_a, ns_b, if_a, if_b, ip_a, ip_b;
  bool ok = false;
};

bool netns_available() {
  if (geteuid() != 0 || access(kIp, X_OK) != 0) return false;
  return run({kIp, "netns", "list"}, {}, 5s).status == 0;
}

TEST(LinkTwoHosts, WorksAcrossVethAndLinkDownIsDetected) {
  if (!netns_available()) GTEST_SKIP() << "needs root and `ip netns` (iproute2)";
  TwoHosts hosts;
  ASSERT_TRUE(hosts.ok) << "could not create namespaces/veth";
  ChildProcess daemon({kIp, "netns", "exec", hosts.ns_a, tests_bin("link_peer"), "daemon",
                       "--iface", hosts.if_a, "--peer", hosts.ip_b});
  ASSERT_TRUE(daemon.wait_for_line("READY", 10s)) << daemon.history_text();
  ChildProcess client({kIp, "netns", "exec", hosts.ns_b, tests_bin("link_peer"), "drive", "--name",
                       "remote", "--iface", hosts.if_b, "--peer", hosts.ip_a});
  ASSERT_TRUE(client.wait_for_line("ENGAGED", 15s)) << client.history_text() << "\n--- daemon:\n"
                                                    << daemon.history_text();
  ASSERT_TRUE(daemon.wait_for_line("COMMAND 20 ", 5s)) << daemon.history_text();

  const auto down_at = std::chrono::steady_clock::now();
  ASSERT_TRUE(sh({kIp, "-n", hosts.ns_b, "link", "set", hosts.if_b, "down"}));
  const auto lost = daemon.wait_for_line("EVENT liveliness lost", 3s);
  ASSERT_TRUE(lost) << daemon.history_text();
  const auto ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - down_at).count();
  std::printf("two hosts: link down -> liveliness lost after %.0f ms\n", ms);
  EXPECT_NE(lost->find("lease expired"), std::string::npos) << *lost;
  EXPECT_TRUE(daemon.wait_for_line("EVENT lease lost", 1s)) << daemon.history_text();
  EXPECT_TRUE(daemon.wait_for_line("SAFE_STOP", 1s)) << daemon.history_text();
  // A 300 ms lease here (not 100): two namespaces on a loaded shared machine must not see
  // false losses; the 100 ms figure is measured by LinkLiveliness on loopback.
  EXPECT_LE(ms, 400.0);
}

}  // namespace
}  // namespace zeus::link::test
