// Property test over 10^5 random command streams (10^4 in Debug/coverage/sanitizer builds); see
// property_streams.hpp for what is generated and checked.
//   ZEUS_SAFETY_PROPERTY_STREAMS=N overrides the count (bench_safety runs 10^6 in ./zeus perf).
#include <gtest/gtest.h>

#include <cstdio>

#include "property_streams.hpp"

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
constexpr long kDefaultStreams = 100000;
#else
constexpr long kDefaultStreams = 10000;
#endif

TEST(Property, RandomStreamsStayInsideTheEnvelope) {
  const PropertySummary s = run_property_streams(property_streams_from_env(kDefaultStreams));
  EXPECT_EQ(s.failures, 0) << s.first_failure;
  // The streams must actually exercise the engaged and safe-stop paths.
  const auto total = static_cast<double>(s.steps);
  EXPECT_GT(static_cast<double>(s.engaged_steps), 0.2 * total);
  EXPECT_GT(static_cast<double>(s.safe_stop_steps), 0.02 * total);
  std::printf("%ld streams x %d steps: %.1f%% engaged, %.1f%% safe stop\n", s.streams,
              kStepsPerStream, 100.0 * static_cast<double>(s.engaged_steps) / total,
              100.0 * static_cast<double>(s.safe_stop_steps) / total);
}

}  // namespace
}  // namespace zeus::safety::test
