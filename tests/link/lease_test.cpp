// The lease from the client's side: sequence numbers count per lease, and a client
// that lost its lease (stopped and continued) is told so by the library, and zeusctl says it.
#include <gtest/gtest.h>
#include <signal.h>

#include <limits>
#include <thread>

#include "process.hpp"
#include "zeus/client/client.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/interface/text.hpp"
#include "zeus/interface/time.hpp"

namespace zeus::link::test {
namespace {

using namespace std::chrono_literals;

class LinkLease : public ::testing::Test {
 protected:
  void SetUp() override {
    daemon_ =
        std::make_unique<ChildProcess>(std::vector<std::string>{tests_bin("link_peer"), "daemon"});
    ASSERT_TRUE(daemon_->wait_for_line("READY", 10s)) << daemon_->history_text();
  }
  static client::ClientConfig config(const std::string& name) {
    client::ClientConfig c;
    c.name = name;
    c.dds.domain_id = test_domain();
    c.reply_timeout = 3s;
    return c;
  }
  std::unique_ptr<ChildProcess> daemon_;
};

interface::Command wire(std::uint64_t sequence) {
  static const std::string name = "seq";
  interface::Command c {};
  c.header.stamp = interface::to_time(hal::realtime_ns());
  interface::set_text(c.commander_name, name);
  c.sequence_number = sequence;
  c.gear = interface::kGearUnchanged;
  return c;
}

// A history kept across leases would lock out for good a participant that once sent
// UINT64_MAX (nothing is above it); the sequence history is the lease's, so after a re-arm the
// client's own numbering is accepted again.
TEST_F(LinkLease, SequenceNumbersArePerLease) {
  client::Client car(config("sequencer"));
  ASSERT_TRUE(car.wait_for_daemon(10s));
  ASSERT_TRUE(car.arm()) << daemon_->history_text();
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  ASSERT_TRUE(car.send_wire(wire(max)));
  ASSERT_TRUE(daemon_->wait_for_line("COMMAND " + std::to_string(max) + " ", 3s))
      << daemon_->history_text();
  ASSERT_TRUE(car.disarm());
  ASSERT_TRUE(car.arm());
  client::Command c;
  c.steer_rad = 0.01;
  const std::uint64_t next = car.next_sequence();
  ASSERT_TRUE(car.send(c));
  EXPECT_TRUE(daemon_->wait_for_line("COMMAND " + std::to_string(next) + " ", 3s))
      << "the new lease's first command was rejected\n"
      << daemon_->history_text();
}

// Within one lease the numbers must still increase.
TEST_F(LinkLease, ALeasesCommandsMustIncrease) {
  client::Client car(config("sequencer"));
  ASSERT_TRUE(car.wait_for_daemon(10s));
  ASSERT_TRUE(car.arm()) << daemon_->history_text();
  ASSERT_TRUE(car.send_wire(wire(100)));
  ASSERT_TRUE(daemon_->wait_for_line("COMMAND 100 ", 3s)) << daemon_->history_text();
  ASSERT_TRUE(car.send_wire(wire(50)));
  ASSERT_TRUE(car.send_wire(wire(101)));
  ASSERT_TRUE(daemon_->wait_for_line("COMMAND 101 ", 3s)) << daemon_->history_text();
  for (const auto& line : daemon_->history())
    EXPECT_EQ(line.find("COMMAND 50 "), std::string::npos) << line;
}

// A client stopped (SIGSTOP) longer than its liveliness lease loses the lease; continued, it
// must be told, not silently rejected: the library reports the loss (link_peer prints it).
TEST_F(LinkLease, StoppedClientIsToldItLostTheLease) {
  ChildProcess client({tests_bin("link_peer"), "drive", "--name", "sleeper", "--rate", "50"});
  ASSERT_TRUE(client.wait_for_line("ENGAGED", 10s)) << client.history_text();
  std::this_thread::sleep_for(200ms);
  ::kill(client.pid(), SIGSTOP);
  ASSERT_TRUE(daemon_->wait_for_line("EVENT lease lost", 3s)) << daemon_->history_text();
  ::kill(client.pid(), SIGCONT);
  const auto lost = client.wait_for_line("LEASE_LOST", 3s);
  ASSERT_TRUE(lost) << client.history_text();
  EXPECT_NE(lost->find("no commander"), std::string::npos) << *lost;
}

// zeusctl, stopped while holding the car, says it lost the lease when it runs again.
TEST_F(LinkLease, ZeusctlSaysItLostTheLease) {
  ChildProcess ctl({bin("zeusctl"), "--name", "napper", "arm", "hold", "--for", "10"});
  ASSERT_TRUE(ctl.wait_for_line("hold: sending", 10s)) << ctl.history_text();
  std::this_thread::sleep_for(200ms);
  ::kill(ctl.pid(), SIGSTOP);
  ASSERT_TRUE(daemon_->wait_for_line("EVENT lease lost", 3s)) << daemon_->history_text();
  ::kill(ctl.pid(), SIGCONT);
  EXPECT_TRUE(ctl.wait_for_line("lease lost", 5s)) << ctl.history_text();
  EXPECT_EQ(ctl.wait_exit(), 1) << ctl.history_text();
}

}  // namespace
}  // namespace zeus::link::test
