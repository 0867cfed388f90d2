#include "zeus/daemon/event_loop.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/epoll.h>
#include <unistd.h>

namespace zeus::daemon {
namespace {

TEST(PeriodicTimer, TicksOnAnAbsoluteScheduleAndReportsMissedExpirations) {
  constexpr std::int64_t kPeriod = 5'000'000;
  PeriodicTimer timer(kPeriod);
  EventLoop loop;
  std::uint64_t total = 0;
  loop.add(timer.fd(), EPOLLIN, [&](std::uint32_t) { total += timer.consume(); });
  const std::int64_t begin = monotonic_now_ns();
  while (total < 4) loop.run_once(100);
  const std::int64_t deadline = timer.last_deadline_ns();
  EXPECT_LE(deadline, monotonic_now_ns());
  EXPECT_GE(monotonic_now_ns() - begin, 3 * kPeriod);
  usleep(20'000);  // sleep through ~4 periods: they must show up as expirations, not drift
  loop.run_once(100);
  EXPECT_GE(total, 7u);
  EXPECT_EQ((timer.last_deadline_ns() - deadline) % kPeriod, 0);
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
