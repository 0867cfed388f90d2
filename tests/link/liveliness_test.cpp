// The daemon side in this process, a client in a child process: liveliness and deadline QoS as
// inputs to the command watchdog.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "process.hpp"
#include "zeus/link/daemon_link.hpp"
#include "zeus/safety/transitions.hpp"

namespace zeus::link::test {
namespace {

using namespace std::chrono_literals;

// Hosts the real DaemonLink and answers requests with the safety core's transition table.
class HostedDaemon {
 public:
  HostedDaemon() : link_(make_config()) {
    thread_ = std::jthread([this](std::stop_token stop) {
      while (!stop.stop_requested()) {
        for (const auto& r : link_.take_requests()) {
          const auto next = safety::next_mode(mode_, safety::event_of(r.request));
          if (next) mode_ = *next;
          link_.reply(r,
                      {r.request, next.has_value(),
                       next ? safety::Refusal::kNone : safety::Refusal::kNotAllowedInMode, mode_});
        }
        if (link_.take_command()) ++commands_;
        link_.tick();
        // A supervisor publishes its status: clients bind to the participant that does.
        if (++steps_ % 50 == 0) {
          StatusInputs in;
          in.mode = mode_;
          in.feedback_complete = true;
          link_.publish_status(in);
        }
        std::this_thread::sleep_for(1ms);
      }
    });
  }
  static LinkConfig make_config() {
    LinkConfig c;
    c.dds.domain_id = test_domain();
    return c;
  }
  // Polls events until one of `kind` arrives (or was seen already since the last forget());
  // returns it with when it was seen (steady clock), or nullopt.
  std::optional<std::pair<LinkEvent, std::chrono::steady_clock::time_point>> wait_event(
      LinkEvent::Kind kind, std::chrono::milliseconds timeout) {
    for (const auto& e : seen_) {
      if (e.kind == kind) return std::make_pair(e, std::chrono::steady_clock::now());
    }
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      std::optional<LinkEvent> found;
      for (auto& e : link_.take_events()) {
        seen_.push_back(e);
        if (e.kind == kind && !found) found = e;
      }
      if (found) return std::make_pair(*found, std::chrono::steady_clock::now());
      std::this_thread::sleep_for(500us);
    }
    return std::nullopt;
  }
  int commands() const { return commands_; }
  DaemonLink& link() { return link_; }
  void forget() {
    link_.take_events();
    seen_.clear();
  }

 private:
  DaemonLink link_;
  safety::Mode mode_ = safety::Mode::kStandby;
  std::atomic<int> commands_{0};
  std::uint64_t steps_ = 0;
  std::vector<LinkEvent> seen_;
  std::jthread thread_;
};

TEST(LinkLiveliness, KilledClientIsDetectedWithinItsLease) {
  HostedDaemon daemon;
  ChildProcess client({tests_bin("link_peer"), "drive", "--name", "doomed", "--rate", "50"});
  ASSERT_TRUE(client.wait_for_line("ENGAGED", 10s)) << client.history_text();
  for (int i = 0; i < 200 && daemon.commands() < 5; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_GE(daemon.commands(), 5);
  ASSERT_TRUE(daemon.link().stats().lease);
  daemon.forget();

  const auto killed = std::chrono::steady_clock::now();
  client.kill_hard();
  const auto lost = daemon.wait_event(LinkEvent::Kind::kLivelinessLost, 2s);
  ASSERT_TRUE(lost) << "liveliness loss never reported";
  const auto detect_ms = std::chrono::duration<double, std::milli>(lost->second - killed).count();
  std::printf("liveliness lost detected %.1f ms after SIGKILL (lease 100 ms)\n", detect_ms);
  EXPECT_EQ(lost->first.detail, "lease expired");
  // The lease is 100 ms; the last assertion was up to one heartbeat period (20 ms) before the
  // kill, so detection must come within the lease plus scheduling slack.
  EXPECT_LE(detect_ms, 130.0);
  const auto lease_lost = daemon.wait_event(LinkEvent::Kind::kLeaseLost, 100ms);
  ASSERT_TRUE(lease_lost);
  EXPECT_EQ(lease_lost->first.detail, "liveliness lost");
  EXPECT_EQ(lease_lost->first.lease_end, LeaseEnd::kLivelinessLost);
  EXPECT_FALSE(daemon.link().stats().lease);
  EXPECT_EQ(daemon.link().stats().authority.liveliness_lost, 1u);
}

TEST(LinkLiveliness, DeadlineMissedWhenCommandsPauseButClientStaysAlive) {
  HostedDaemon daemon;
  ChildProcess client(
      {tests_bin("link_peer"), "drive", "--name", "pauser", "--rate", "50", "--commands", "10"});
  ASSERT_TRUE(client.wait_for_line("COMMANDS_DONE", 10s)) << client.history_text();
  const auto done = std::chrono::steady_clock::now();
  const auto missed = daemon.wait_event(LinkEvent::Kind::kDeadlineMissed, 1s);
  ASSERT_TRUE(missed);
  const auto ms = std::chrono::duration<double, std::milli>(missed->second - done).count();
  std::printf("deadline miss reported %.1f ms after the last command (deadline 100 ms)\n", ms);
  EXPECT_LE(ms, 150.0);
  // The heartbeat keeps the client alive: no liveliness loss, the lease stays.
  EXPECT_FALSE(daemon.wait_event(LinkEvent::Kind::kLivelinessLost, 300ms));
  ASSERT_TRUE(daemon.link().stats().lease);
  EXPECT_EQ(daemon.link().stats().deadline_missed, 1u);  // once per pause, not per period
}

TEST(LinkLiveliness, CleanExitReleasesLease) {
  HostedDaemon daemon;
  {
    ChildProcess client({tests_bin("link_peer"), "drive", "--name", "polite", "--commands", "3"});
    ASSERT_TRUE(client.wait_for_line("COMMANDS_DONE", 10s)) << client.history_text();
  }  // SIGTERM: the client deletes its participant
  const auto lost = daemon.wait_event(LinkEvent::Kind::kLeaseLost, 2s);
  ASSERT_TRUE(lost);
  // Deleting the participant is liveliness lost, not a release (only disarm releases): an
  // engaged zeusd safe-stops at once instead of waiting for the command timeout.
  EXPECT_EQ(lost->first.lease_end, LeaseEnd::kLivelinessLost);
  EXPECT_FALSE(daemon.link().stats().lease);
}

}  // namespace
}  // namespace zeus::link::test
