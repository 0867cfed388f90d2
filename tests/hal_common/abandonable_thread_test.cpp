#include "zeus/hal/abandonable_thread.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>

namespace zeus::hal {
namespace {

using namespace std::chrono_literals;

TEST(AbandonableThread, FinishJoinsABodyThatReturns) {
  AbandonableThread thread;
  auto ran = std::make_shared<std::atomic<bool>>(false);
  thread.start([ran] { *ran = true; });
  EXPECT_TRUE(thread.finish(2s));
  EXPECT_TRUE(*ran);
  EXPECT_FALSE(thread.joinable());
  EXPECT_TRUE(thread.finish(0ms));  // twice is harmless
}

TEST(AbandonableThread, FinishDetachesAStuckBodyWithinItsTimeout) {
  AbandonableThread thread;
  auto release = std::make_shared<std::atomic<bool>>(false);
  auto done = std::make_shared<std::atomic<bool>>(false);
  thread.start([release, done] {
    while (!*release) std::this_thread::sleep_for(1ms);  // a read that never returns
    *done = true;
  });
  const auto before = std::chrono::steady_clock::now();
  EXPECT_FALSE(thread.finish(50ms));
  EXPECT_LT(std::chrono::steady_clock::now() - before, 2s);
  EXPECT_FALSE(thread.joinable());
  *release = true;  // the detached body still owns its state and ends normally
  for (int i = 0; i < 2000 && !*done; ++i) std::this_thread::sleep_for(1ms);
  EXPECT_TRUE(*done);
}

TEST(AbandonableThread, AnEscapingExceptionEndsTheThreadNotTheProcess) {
  AbandonableThread thread;
  thread.start([] { throw std::runtime_error("device vanished"); });
  EXPECT_TRUE(thread.finish(2s));
}

TEST(AbandonableThread, DestroyingWithoutFinishDoesNotTerminate) {
  auto release = std::make_shared<std::atomic<bool>>(false);
  {
    AbandonableThread thread;
    thread.start([release] {
      while (!*release) std::this_thread::sleep_for(1ms);
    });
  }
  *release = true;
}

}  // namespace
}  // namespace zeus::hal
