// The random-stream property check shared by the property test (10^5 streams) and
// bench_safety (10^6 streams, ./zeus perf): random walks, spikes, NaN/inf, stale gaps, driver
// overrides, random requests and jittery step times against a simple car. Every emitted
// setpoint and frame must stay inside the envelope and on the whitelist, and nothing may be
// actuated in ENGAGED on a command older than the timeout (a controller that dies must not
// leave its last command in force).
#pragma once

#include <cstdint>
#include <string>

namespace zeus::safety::test {

constexpr int kStepsPerStream = 40;

struct PropertySummary {
  long streams = 0;
  long failures = 0;
  std::string first_failure;  // "stream i: step k ...: property"
  std::uint64_t steps = 0;
  std::uint64_t engaged_steps = 0;
  std::uint64_t safe_stop_steps = 0;
};

// Runs `streams` seeded streams (seed from the index: reproducible); stops after 5 failures.
PropertySummary run_property_streams(long streams);

// ZEUS_SAFETY_PROPERTY_STREAMS when set (> 0), else `fallback`.
// A positive count from environment variable `name`, or `fallback` when it is unset or not one.
long count_from_env(const char* name, long fallback);
long property_streams_from_env(long fallback);

}  // namespace zeus::safety::test
