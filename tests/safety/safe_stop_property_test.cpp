// Property test: the safe stop dominates every pre-stop actuation, over 10^5 random stops
// (10^4 in Debug/coverage/sanitizer builds); see safe_stop_streams.hpp for what is generated
// and checked.
//   ZEUS_SAFETY_SAFE_STOP_STREAMS=N overrides the count (bench_safety runs 10^6 in ./zeus perf).
#include <gtest/gtest.h>

#include <cstdio>

#include "safe_stop_streams.hpp"

namespace zeus::safety::test {
namespace {

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ZEUS_SAFETY_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define ZEUS_SAFETY_SANITIZED 1
#endif

#if defined(NDEBUG) && !defined(ZEUS_SAFETY_SANITIZED)
constexpr long kDefaultStops = 100000;
#else
constexpr long kDefaultStops = 10000;
#endif

TEST(Property, SafeStopDominatesEveryPreStopActuation) {
  const SafeStopSummary s = run_safe_stop_streams(safe_stop_streams_from_env(kDefaultStops));
  EXPECT_EQ(s.failures, 0) << s.first_failure;
  // Half the stops start slow enough to reach standstill (and the brake hold) in the horizon.
  EXPECT_GT(s.standstills, s.stops / 4);
  std::printf("%ld stops, %llu steps, %ld reached standstill\n", s.stops,
              static_cast<unsigned long long>(s.steps), s.standstills);
}

}  // namespace
}  // namespace zeus::safety::test
