// Property tests, 10^5 random cases each (10^4 in Debug/coverage/sanitizer builds):
//  - command streams stay inside the envelope (property_streams.hpp says what is generated);
//    ZEUS_SAFETY_PROPERTY_STREAMS=N overrides the count;
//  - the safe stop dominates every pre-stop actuation (safe_stop_streams.hpp);
//    ZEUS_SAFETY_SAFE_STOP_STREAMS=N overrides the count.
// bench_safety runs 10^6 of each in ./zeus perf.
#include <gtest/gtest.h>

#include <cstdio>

#include "property_streams.hpp"
#include "safe_stop_streams.hpp"

namespace zeus::safety::test {
namespace {

// Sanitizer trees look for memory errors, not rare envelope paths: they run a tenth.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ZEUS_SAFETY_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define ZEUS_SAFETY_SANITIZED 1
#endif

#if defined(NDEBUG) && !defined(ZEUS_SAFETY_SANITIZED)
constexpr long kDefaultCount = 100000;
#else
constexpr long kDefaultCount = 10000;
#endif

TEST(Property, RandomStreamsStayInsideTheEnvelope) {
  const PropertySummary s = run_property_streams(property_streams_from_env(kDefaultCount));
  EXPECT_EQ(s.failures, 0) << s.first_failure;
  // The streams must actually exercise the engaged and safe-stop paths.
  const auto total = static_cast<double>(s.steps);
  EXPECT_GT(static_cast<double>(s.engaged_steps), 0.2 * total);
  EXPECT_GT(static_cast<double>(s.safe_stop_steps), 0.02 * total);
  std::printf("%ld streams x %d steps: %.1f%% engaged, %.1f%% safe stop\n", s.streams,
              kStepsPerStream, 100.0 * static_cast<double>(s.engaged_steps) / total,
              100.0 * static_cast<double>(s.safe_stop_steps) / total);
}

TEST(Property, SafeStopDominatesEveryPreStopActuation) {
  const SafeStopSummary s = run_safe_stop_streams(safe_stop_streams_from_env(kDefaultCount));
  EXPECT_EQ(s.failures, 0) << s.first_failure;
  // Half the stops start slow enough to reach standstill (and the brake hold) in the horizon.
  EXPECT_GT(s.standstills, s.stops / 4);
  std::printf("%ld stops, %llu steps, %ld reached standstill\n", s.stops,
              static_cast<unsigned long long>(s.steps), s.standstills);
}

}  // namespace
}  // namespace zeus::safety::test
