// Health every driver reports (GNSS, LIDAR, camera, CAN): what the daemon aggregates and the
// safety core reacts to. Plain values; the driver fills them, time is passed in.
#pragma once

#include <cstdint>
#include <string>

namespace zeus::hal {

enum class HealthStatus : std::uint8_t {
  kOk,       // samples arriving at the expected rate
  kDegraded, // arriving, but late, lossy or with errors
  kStale,    // no sample within 2x the expected period
  kDead,     // driver stopped, crashed or never started
};

struct DriverHealth {
  std::string name;               // "gnss", "lidar", "camera_front", ...
  HealthStatus status = HealthStatus::kDead;
  double expected_rate_hz = 0.0;  // from configuration
  double measured_rate_hz = 0.0;  // over the last second
  std::int64_t last_sample_ns = 0;  // monotonic time of the newest sample, 0 = none yet
  std::uint64_t samples = 0;
  std::uint64_t errors = 0;  // malformed input rejected (bad checksum, short packet, ...)
  std::uint64_t drops = 0;   // data known lost (packet gaps, queue overflow)
  std::string detail;        // last error, human readable
};

// Status from timing alone: stale after 2x the expected period without a sample.
constexpr HealthStatus status_from_age(std::int64_t now_ns, std::int64_t last_sample_ns,
                                       double expected_rate_hz) {
  if (last_sample_ns == 0) return HealthStatus::kDead;
  if (expected_rate_hz <= 0.0) return HealthStatus::kOk;
  const auto period_ns = static_cast<std::int64_t>(1e9 / expected_rate_hz);
  return (now_ns - last_sample_ns) > 2 * period_ns ? HealthStatus::kStale : HealthStatus::kOk;
}

constexpr const char* to_string(HealthStatus s) {
  switch (s) {
    case HealthStatus::kOk: return "ok";
    case HealthStatus::kDegraded: return "degraded";
    case HealthStatus::kStale: return "stale";
    case HealthStatus::kDead: return "dead";
  }
  return "?";
}

}  // namespace zeus::hal
