#include "zeus/daemon/event_loop.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/epoll.h>
#include <unistd.h>

#include "zeus/hal/clock.hpp"

namespace zeus::daemon {
namespace {

TEST(OneShotTimer, FiresOnceAtItsAbsoluteTimeAndCanBeRearmedEarlier) {
  OneShotTimer timer;
  EventLoop loop;
  int fired = 0;
  std::int64_t fired_at = 0;
  loop.add(timer.fd(), EPOLLIN, [&](std::uint32_t) {
    if (timer.consume()) {
      ++fired;
      fired_at = hal::monotonic_ns();
    }
  });
  const std::int64_t begin = hal::monotonic_ns();
  timer.arm_at(begin + 500'000'000);
  timer.arm_at(begin + 5'000'000);  // pulled in: the later time is forgotten
  while (fired == 0) loop.run_once(1000);
  EXPECT_GE(fired_at, begin + 5'000'000);
  EXPECT_LT(fired_at, begin + 500'000'000);
  EXPECT_FALSE(timer.armed());
  EXPECT_EQ(loop.run_once(20), 0);  // one-shot: nothing more
  EXPECT_EQ(fired, 1);
}

TEST(SignalSet, DeliversSignalsThroughTheFd) {
  SignalSet signals({SIGUSR2});
  EventLoop loop;
  int received = 0;
  loop.add(signals.fd(), EPOLLIN, [&](std::uint32_t) {
    while (auto s = signals.next()) received = *s;
  });
  ::kill(::getpid(), SIGUSR2);
  loop.run_once(1000);
  EXPECT_EQ(received, SIGUSR2);
}

TEST(EventLoop, HandlerMayRemoveItself) {
  EventLoop loop;
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  UniqueFd read_end(fds[0]);
  UniqueFd write_end(fds[1]);
  int calls = 0;
  loop.add(read_end.get(), EPOLLIN, [&](std::uint32_t) {
    ++calls;
    loop.remove(read_end.get());
  });
  ASSERT_EQ(::write(write_end.get(), "x", 1), 1);
  loop.run_once(100);
  loop.run_once(10);
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace zeus::daemon
