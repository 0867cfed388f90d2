#include "zeus/hal/backoff.hpp"

#include <gtest/gtest.h>

namespace zeus::hal {
namespace {

TEST(Backoff, DoublesUpToTheMostAndStartsAgainAfterASuccess) {
  Backoff backoff(100, 350);
  EXPECT_EQ(backoff.next_ns(), 100);
  EXPECT_EQ(backoff.next_ns(), 200);
  EXPECT_EQ(backoff.next_ns(), 350);
  EXPECT_EQ(backoff.next_ns(), 350);
  backoff.reset();
  EXPECT_EQ(backoff.next_ns(), 100);
  EXPECT_EQ(backoff.next_ns(), 200);
}

TEST(Backoff, AFirstWaitAboveTheMostIsKeptOnceThenCapped) {
  Backoff backoff(5000, 2000);
  EXPECT_EQ(backoff.next_ns(), 5000);
  EXPECT_EQ(backoff.next_ns(), 2000);
}

}  // namespace
}  // namespace zeus::hal
