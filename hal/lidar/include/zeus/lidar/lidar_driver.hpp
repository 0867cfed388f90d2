// The LIDAR driver the daemon runs: one thread (hal::ReadingLoop) reads the packet source, the
// scanner turns packets into revolutions, revolutions go to a bounded queue (oldest dropped,
// counted) and an optional callback. The daemon's control loop only ever calls health() and
// pop(), which never wait on the driver thread beyond a short mutex. A watchdog inside the
// thread reopens a live source that errors or goes silent; a replay is read once (a damaged or
// unreadable capture is reported as an error and the driver finishes). health() reports a
// stalled thread as dead.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "zeus/hal/health.hpp"
#include "zeus/hal/reading_loop.hpp"
#include "zeus/lidar/point_cloud.hpp"
#include "zeus/lidar/scanner.hpp"

namespace zeus::lidar {

struct LidarDriverConfig {
  std::string name = "lidar";
  std::string source = "udp::2368";  // see packet_source.hpp
  ScannerConfig scanner;
  double expected_rate_hz = 10.0;      // revolutions per second (rpm / 60)
  std::size_t queue_depth = 4;         // revolutions kept for pop()
  int reopen_after_silence_ms = 2000;  // watchdog: reopen a source silent this long
  int reopen_backoff_ms = 500;         // wait between failed opens
  int hung_after_ms = 1000;            // thread heartbeat older than this = dead
  // Monotonic clock for health (time is an input; tests may pass their own).
  std::function<std::int64_t()> monotonic_ns;
};

using CloudPtr = std::shared_ptr<const PointCloud>;

// The reading loop's start, stop, pop, health and finished, with the LIDAR's Reader. stop()
// waits up to its timeout; a thread that does not finish (stuck in a callback) is detached —
// it owns its state, so this stays safe — and reported dead.
class LidarDriver : public hal::ReadingLoop<PointCloud> {
 public:
  // Runs on the driver thread: keep it short (hand the cloud to another queue). Exceptions
  // are caught and counted as errors.
  using CloudCallback = Callback;

  // Throws CalibrationError; never SourceError: the source opens on the thread (a live one is
  // retried, a replay that cannot be read ends the driver).
  explicit LidarDriver(const LidarDriverConfig& config, CloudCallback on_cloud = {});
};

}  // namespace zeus::lidar
