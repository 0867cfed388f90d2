#include "zeus/daemon/process_threads.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <future>
#include <thread>

namespace zeus::daemon {
namespace {

using namespace std::chrono_literals;

pid_t current_tid() {
  return static_cast<pid_t>(::syscall(SYS_gettid));
}

TEST(ProcessThreads, ListsTheThreadsOfThisProcessWithTheirNames) {
  std::promise<pid_t> tid;
  std::atomic<bool> done = false;
  std::thread worker([&] {
    ::pthread_setname_np(::pthread_self(), "zeus-probe");
    tid.set_value(current_tid());
    while (!done) std::this_thread::sleep_for(1ms);
  });
  const pid_t worker_tid = tid.get_future().get();
  const auto ids = process_thread_ids();
  EXPECT_TRUE(ids.contains(::getpid()));
  EXPECT_TRUE(ids.contains(worker_tid));
  EXPECT_EQ(thread_name(worker_tid), "zeus-probe");
  done = true;
  worker.join();
  EXPECT_FALSE(process_thread_ids().contains(worker_tid));
  EXPECT_EQ(thread_name(worker_tid), "");  // gone: no name, not an error
}

// The race zeusd bridges: a thread that renames itself only some time after it was created.
TEST(ProcessThreads, WaitsForAThreadThatNamesItselfLate) {
  const std::string creator = thread_name(current_tid());
  std::promise<pid_t> tid;
  std::atomic<bool> rename = false, done = false;
  std::thread late([&] {
    tid.set_value(current_tid());
    while (!rename) std::this_thread::sleep_for(1ms);
    ::pthread_setname_np(::pthread_self(), "late-name");
    while (!done) std::this_thread::sleep_for(1ms);
  });
  const pid_t late_tid = tid.get_future().get();
  EXPECT_EQ(thread_name(late_tid), creator);
  EXPECT_FALSE(wait_until_named({late_tid}, creator, 20ms));
  std::thread renamer([&] {
    std::this_thread::sleep_for(30ms);
    rename = true;
  });
  EXPECT_TRUE(wait_until_named({late_tid}, creator, 5s));
  EXPECT_EQ(thread_name(late_tid), "late-name");
  done = true;
  renamer.join();
  late.join();
}

}  // namespace
}  // namespace zeus::daemon
