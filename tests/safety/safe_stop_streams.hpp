// The safe-stop dominance property, shared by the property test (10^5 stops) and bench_safety
// (10^6, ./zeus perf): from a random pre-stop actuation (accel, brake, steering) at a random
// speed, a stop (estop, disengage or command timeout) is simulated with a point mass driven by
// what the frames command (the profile encoder's propulsion / friction-brake split). At every
// step: no propulsion, the friction brake never below the step before, the deceleration never
// below the one before the stop nor the step before and at least the ramp toward
// |safe_stop_decel| at safe_stop_jerk, the car never speeding up, the steering held within its
// rate; at standstill the brake held.
#pragma once

#include <cstdint>
#include <string>

namespace zeus::safety::test {

struct SafeStopSummary {
  long stops = 0;
  long failures = 0;
  std::string first_failure;  // "stop i (pre-stop ...): step k: property"
  std::uint64_t steps = 0;
  long standstills = 0;  // stops that reached standstill within the horizon
};

// Runs `stops` seeded stops (seed from the index: reproducible); stops after 5 failures.
SafeStopSummary run_safe_stop_streams(long stops);

// ZEUS_SAFETY_SAFE_STOP_STREAMS when set (> 0), else `fallback`.
long safe_stop_streams_from_env(long fallback);

}  // namespace zeus::safety::test
