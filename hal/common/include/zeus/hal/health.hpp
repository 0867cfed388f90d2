// Health every driver reports (GNSS, LIDAR, camera, CAN): what the daemon aggregates and the
// safety core reacts to. Plain values; the driver fills them, time is passed in.
#pragma once

#include <cstdint>
#include <string>

namespace zeus::hal {

enum class HealthStatus : std::uint8_t {
  kOk,        // samples arriving at the expected rate
  kDegraded,  // arriving, but late, lossy or with errors
  kStale,     // no sample within 2x the expected period
  kDead,      // driver stopped, crashed or never started
};

struct DriverHealth {
  std::string name;  // "gnss", "lidar", "camera_front", ...
  HealthStatus status = HealthStatus::kDead;
  double expected_rate_hz = 0.0;    // from configuration
  double measured_rate_hz = 0.0;    // over the last second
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
    case HealthStatus::kOk:
      return "ok";
    case HealthStatus::kDegraded:
      return "degraded";
    case HealthStatus::kStale:
      return "stale";
    case HealthStatus::kDead:
      return "dead";
  }
  return "?";
}

// How a driver's own reading thread stands, for judge_reading_thread().
struct ReaderThreadState {
  bool running = false;
  bool finished = false;  // a finite source (file, replay) ended
  std::int64_t started_ns = 0;
  std::int64_t heartbeat_ns = 0;  // last time the thread came back from its source
  std::int64_t hung_after_ns = 0;
  const char* hung_detail = "reading thread unresponsive";
};

// The verdict every reading-thread driver (LIDAR, camera) gives, on top of the counters it
// filled into `h`: dead when its thread is not running or has not come back from a read within
// hung_after_ns; else stale by the newest sample's age (also before the first one); degraded
// when `lossy`, or below 80% of the expected rate once it has had 1.5 s to get going.
inline void judge_reading_thread(DriverHealth& h, const ReaderThreadState& t, std::int64_t now_ns,
                                 bool lossy = false) {
  if (!t.running) {
    h.status = HealthStatus::kDead;
    if (h.detail.empty()) h.detail = t.finished ? "replay finished" : "not running";
    return;
  }
  if (now_ns - t.heartbeat_ns > t.hung_after_ns) {
    h.status = HealthStatus::kDead;
    h.detail = t.hung_detail;
    return;
  }
  h.status = status_from_age(now_ns, h.last_sample_ns, h.expected_rate_hz);
  if (h.status == HealthStatus::kDead) h.status = HealthStatus::kStale;  // no sample yet
  const bool slow =
      now_ns - t.started_ns > 1'500'000'000 && h.measured_rate_hz < 0.8 * h.expected_rate_hz;
  if (h.status == HealthStatus::kOk && (lossy || slow)) h.status = HealthStatus::kDegraded;
}

}  // namespace zeus::hal
