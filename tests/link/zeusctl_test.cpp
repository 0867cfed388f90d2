// zeusctl driven as a user would (argv and an interactive shell on a pty) against the real
// daemon side of the link (link_peer daemon).
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "process.hpp"

namespace zeus::link::test {
namespace {

using namespace std::chrono_literals;

// A program on a pseudo-terminal, as in a terminal window.
class PtyProcess {
 public:
  explicit PtyProcess(std::vector<std::string> argv) {
    std::string env = domain_env();
    pid_ = forkpty(&master_, nullptr, nullptr, nullptr);
    if (pid_ == 0) {
      putenv(env.data());
      std::vector<char*> args;
      for (auto& s : argv) args.push_back(s.data());
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
  }
  ~PtyProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (master_ >= 0) close(master_);
  }
  void type(const std::string& text) {
    ASSERT_EQ(write(master_, text.data(), text.size()), static_cast<ssize_t>(text.size()));
  }
  // Reads until `needle` appeared in the output since the last call, or the timeout.
  bool expect(const std::string& needle, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto at = output_.find(needle, consumed_);
      if (at != std::string::npos) {
        consumed_ = at + needle.size();
        return true;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      pollfd p{master_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char buf[4096];
      const ssize_t n = read(master_, buf, sizeof buf);
      if (n <= 0) return false;
      output_.append(buf, static_cast<std::size_t>(n));
    }
  }
  int wait_exit() {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  const std::string& output() const { return output_; }

 private:
  pid_t pid_ = -1;
  int master_ = -1;
  std::string output_;
  std::size_t consumed_ = 0;
};

class Zeusctl : public ::testing::Test {
 protected:
  void SetUp() override {
    daemon_ =
        std::make_unique<ChildProcess>(std::vector<std::string>{tests_bin("link_peer"), "daemon"});
    ASSERT_TRUE(daemon_->wait_for_line("READY", 10s)) << daemon_->history_text();
  }
  RunResult zeusctl(std::vector<std::string> args) {
    args.insert(args.begin(), bin("zeusctl"));
    return run(args);
  }
  std::unique_ptr<ChildProcess> daemon_;
};

TEST_F(Zeusctl, ChainedSessionDrivesAndStops) {
  const auto r = zeusctl({"--name", "bench-operator", "--lease-ms", "500", "arm", "engage", "gear",
                          "D", "steer", "5", "accel", "0.5", "hold", "--for", "0.5", "estop"});
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("arm: accepted (state ARMED)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("engage: accepted (state ENGAGED)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("hold: done"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("estop: accepted (state SAFE_STOP)"), std::string::npos) << r.output;
  // The daemon side received the manual command as the safety core will see it.
  const auto gear = daemon_->wait_for_line("gear=D", 2s);
  ASSERT_TRUE(gear) << daemon_->history_text();
  EXPECT_NE(gear->find("steer=0.0000"), std::string::npos) << *gear;  // gear came first
  const auto held = daemon_->wait_for_line("steer=0.0873 accel=0.500 brake=0.000 gear=none", 2s);
  EXPECT_TRUE(held) << daemon_->history_text();
  EXPECT_TRUE(daemon_->wait_for_line("REQUEST estop accepted SAFE_STOP from bench-operator", 2s))
      << daemon_->history_text();
}

TEST_F(Zeusctl, RefusalPrintsWhyAndExitsNonZero) {
  const auto r = zeusctl({"engage"});
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("engage: refused: not allowed in the current mode (state STANDBY)"),
            std::string::npos)
      << r.output;
  const auto s = zeusctl({"steer", "3"});  // nobody armed: the authority rejects it
  EXPECT_EQ(s.status, 1) << s.output;
  EXPECT_NE(s.output.find("nobody holds the lease"), std::string::npos) << s.output;
}

TEST_F(Zeusctl, SecondOperatorCannotTakeOver) {
  ChildProcess holder(
      {bin("zeusctl"), "--name", "first-op", "--lease-ms", "500", "arm", "hold", "--for", "5"});
  ASSERT_TRUE(holder.wait_for_line("hold: sending", 10s)) << holder.history_text();
  const auto r = zeusctl({"--name", "intruder", "arm"});
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("arm: refused: first-op holds the lease"), std::string::npos)
      << r.output << "\n--- holder:\n"
      << holder.history_text() << "\n--- daemon:\n"
      << daemon_->history_text();
  // But anyone may stop the car.
  const auto stop = zeusctl({"--name", "intruder", "disarm"});
  EXPECT_EQ(stop.status, 0) << stop.output;
}

TEST_F(Zeusctl, StatusPrintsOnce) {
  const auto r = zeusctl({"status"});
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("supervisor  STANDBY"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("car heard"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("commander   none"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("lidar_top"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("vehicle     speed 0.00 m/s"), std::string::npos) << r.output;
}

TEST(ZeusctlAlone, NoDaemonExitsTwo) {
  const auto r = run({bin("zeusctl"), "--domain", "230", "--timeout-ms", "300", "arm"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("zeusd not found on DDS domain 230"), std::string::npos) << r.output;
}

TEST_F(Zeusctl, InteractiveShellAndWatchOnPty) {
  // A lenient lease: a starved heartbeat on a loaded CI machine must not end the session.
  PtyProcess shell({bin("zeusctl"), "--name", "pty-driver", "--lease-ms", "500", "shell"});
  ASSERT_TRUE(shell.expect("zeusctl> ", 5s)) << shell.output();
  shell.type("arm\n");
  ASSERT_TRUE(shell.expect("arm: accepted (state ARMED)", 10s)) << shell.output();
  shell.type("engage\n");
  ASSERT_TRUE(shell.expect("engage: accepted (state ENGAGED)", 5s)) << shell.output();
  shell.type("steer 5\n");
  ASSERT_TRUE(shell.expect("steer: sent (steer 5.0 deg", 5s)) << shell.output();
  shell.type("gear D\n");
  ASSERT_TRUE(shell.expect("gear: sent", 5s)) << shell.output();
  shell.type("accel 0.5\n");
  ASSERT_TRUE(shell.expect("accel: sent", 5s)) << shell.output();
  shell.type("hold --for 2\n");
  ASSERT_TRUE(shell.expect("hold: sending", 5s)) << shell.output();

  // Meanwhile a watch in another terminal shows the vehicle following.
  PtyProcess watch({bin("zeusctl"), "watch", "--rate", "10", "--count", "100"});
  ASSERT_TRUE(watch.expect("\033[H\033[J", 5s)) << watch.output();
  ASSERT_TRUE(watch.expect("supervisor  ENGAGED", 5s)) << watch.output();
  ASSERT_TRUE(watch.expect("commander   pty-driver", 2s)) << watch.output();
  ASSERT_TRUE(watch.expect("steering 5.00 deg", 5s)) << watch.output();
  ASSERT_TRUE(watch.expect("gear D", 1s)) << watch.output();
  ASSERT_TRUE(watch.expect("lidar_top", 1s)) << watch.output();

  ASSERT_TRUE(shell.expect("hold: done", 5s)) << shell.output();
  shell.type("estop\n");
  ASSERT_TRUE(shell.expect("estop: accepted (state SAFE_STOP)", 5s)) << shell.output();
  ASSERT_TRUE(watch.expect("supervisor  SAFE_STOP", 5s)) << watch.output();
  shell.type("quit\n");
  EXPECT_EQ(shell.wait_exit(), 0);
}

}  // namespace
}  // namespace zeus::link::test
