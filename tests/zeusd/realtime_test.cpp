#include "zeus/daemon/realtime.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <future>
#include <string>
#include <thread>

#include "zeus/daemon/daemon.hpp"
#include "zeus/daemon/process_threads.hpp"

namespace zeus::daemon {
namespace {

using namespace std::chrono_literals;

pid_t current_tid() {
  return static_cast<pid_t>(::syscall(SYS_gettid));
}

// A thread that names itself and idles until the test ends (it only sleeps: harmless even when
// it is given SCHED_FIFO).
class NamedThread {
 public:
  explicit NamedThread(std::string name) {
    auto known = started_.get_future();
    thread_ = std::thread([this, name] {
      ::pthread_setname_np(::pthread_self(), name.c_str());
      started_.set_value(current_tid());
      while (!done_) std::this_thread::sleep_for(1ms);
    });
    tid_ = known.get();
  }
  ~NamedThread() {
    done_ = true;
    thread_.join();
  }
  pid_t tid() const { return tid_; }

 private:
  std::atomic<bool> done_ = false;
  std::promise<pid_t> started_;
  std::thread thread_;
  pid_t tid_ = 0;
};

// Runs `body` on a thread of its own (apply_realtime_priority changes the calling thread).
template <class Body>
void on_fresh_thread(Body body) {
  std::thread runner(body);
  runner.join();
}

DaemonConfig with_priority(std::uint32_t priority) {
  DaemonConfig config;
  config.source = "/etc/zeus/zeusd.yaml";
  config.realtime_priority = priority;
  return config;
}

TEST(Realtime, FindsTheThreadsStartedSinceAListing) {
  const auto before = process_thread_ids();
  NamedThread started("zeus-started");
  const auto found = threads_started_since(before);
  EXPECT_EQ(found, std::set<pid_t>{started.tid()});
  EXPECT_FALSE(found.contains(::getpid()));
  EXPECT_TRUE(threads_started_since(process_thread_ids()).empty());
}

TEST(Realtime, KnowsCyclonesReceiveThreadsByName) {
  EXPECT_TRUE(is_dds_receive_thread("recv"));
  EXPECT_TRUE(is_dds_receive_thread("recvUC"));
  EXPECT_TRUE(is_dds_receive_thread("recvMC"));
  EXPECT_FALSE(is_dds_receive_thread("tev"));
  EXPECT_FALSE(is_dds_receive_thread("dq.builtins"));
  EXPECT_FALSE(is_dds_receive_thread("zeusd"));
  EXPECT_FALSE(is_dds_receive_thread(""));
}

TEST(Realtime, PriorityZeroLeavesEveryThreadAtNormalScheduling) {
  NamedThread receive("recvUC");
  on_fresh_thread([&] {
    apply_realtime_priority(with_priority(0), {receive.tid()});
    EXPECT_EQ(::sched_getscheduler(current_tid()), SCHED_OTHER);
  });
  EXPECT_EQ(::sched_getscheduler(receive.tid()), SCHED_OTHER);
}

TEST(Realtime, RunsTheCallingThreadAndTheReceiveThreadsOnlyAtSchedFifo) {
  NamedThread receive("recvUC");
  NamedThread timer("tev");
  NamedThread outsider("recv");  // a receive thread's name, but not among the DDS threads
  bool permitted = true;
  on_fresh_thread([&] {
    try {
      apply_realtime_priority(with_priority(1), {receive.tid(), timer.tid()});
    } catch (const StartupError& e) {
      permitted = std::string(e.what()).find("Operation not permitted") == std::string::npos;
      if (permitted) ADD_FAILURE() << e.what();
      return;
    }
    EXPECT_EQ(::sched_getscheduler(current_tid()), SCHED_FIFO);
  });
  if (!permitted) GTEST_SKIP() << "no CAP_SYS_NICE here";
  EXPECT_EQ(::sched_getscheduler(receive.tid()), SCHED_FIFO);
  sched_param param{};
  ASSERT_EQ(::sched_getparam(receive.tid(), &param), 0);
  EXPECT_EQ(param.sched_priority, 1);
  EXPECT_EQ(::sched_getscheduler(timer.tid()), SCHED_OTHER);
  EXPECT_EQ(::sched_getscheduler(outsider.tid()), SCHED_OTHER);
}

TEST(Realtime, ARefusalIsAStartupErrorNamingTheKeyTheValueTheThreadAndWhy) {
  // 100 is beyond SCHED_FIFO's range: the kernel refuses it for any caller.
  on_fresh_thread([] {
    try {
      apply_realtime_priority(with_priority(100), {});
      ADD_FAILURE() << "SCHED_FIFO 100 was accepted";
    } catch (const StartupError& e) {
      EXPECT_EQ(std::string(e.what()),
                "/etc/zeus/zeusd.yaml: key 'control.realtime_priority': value 100: cannot run the "
                "control thread at SCHED_FIFO 100: Invalid argument (needs CAP_SYS_NICE or "
                "RLIMIT_RTPRIO >= 100; 0 = normal scheduling)");
    }
    EXPECT_EQ(::sched_getscheduler(current_tid()), SCHED_OTHER);
  });
}

// Threads started after limit_thread_stacks() get that stack (std::thread asks for no size of
// its own); the old default is put back for the rest of the tests.
TEST(Realtime, ThreadsStartedAfterTheLimitGetItsStack) {
  pthread_attr_t old;
  ASSERT_EQ(::pthread_getattr_default_np(&old), 0);
  std::size_t old_size = 0;
  ::pthread_attr_getstacksize(&old, &old_size);
  ASSERT_EQ(limit_thread_stacks(kThreadStackBytes), 0);
  std::size_t seen = 0;
  std::thread([&] {
    pthread_attr_t attr;
    if (::pthread_getattr_np(::pthread_self(), &attr) != 0) return;
    ::pthread_attr_getstacksize(&attr, &seen);
    ::pthread_attr_destroy(&attr);
  }).join();
  ::pthread_attr_setstacksize(&old, old_size);
  ::pthread_setattr_default_np(&old);
  ::pthread_attr_destroy(&old);
  EXPECT_EQ(seen, kThreadStackBytes);
  EXPECT_NE(limit_thread_stacks(1), 0);  // below PTHREAD_STACK_MIN: refused, nothing changed
}

}  // namespace
}  // namespace zeus::daemon
