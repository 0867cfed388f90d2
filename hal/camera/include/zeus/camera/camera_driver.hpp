// The camera driver the daemon runs: a capture thread (hal::ReadingLoop) reads the source,
// stamps each frame with the monotonic clock and hands it to a bounded queue (oldest dropped,
// counted) and an optional callback. Sources that fail or end are reopened after a backoff (the
// watchdog); a read stuck inside OpenCV shows as a stale heartbeat (health kDead) and stop()
// detaches such a thread instead of hanging the daemon — its state is shared, so that is safe.
#pragma once

#include <chrono>
#include <functional>
#include <memory>

#include "zeus/camera/camera.hpp"
#include "zeus/hal/health.hpp"
#include "zeus/hal/reading_loop.hpp"

namespace zeus::camera {

struct CameraDriverConfig {
  CameraConfig camera;
  double expected_rate_hz = 10.0;
  std::size_t queue_depth = 2;
  int reopen_backoff_ms = 500;
  int hung_after_ms = 2000;      // a read blocking this long = driver dead
  bool reopen_finished = false;  // restart a replay that reached its end
};

using FramePtr = std::shared_ptr<const Frame>;

// The reading loop's start, stop, pop, health and finished, with the camera's Reader.
class CameraDriver : public hal::ReadingLoop<Frame> {
 public:
  using FrameCallback = Callback;  // runs on the capture thread
  explicit CameraDriver(const CameraDriverConfig& config, FrameCallback on_frame = {});
};

}  // namespace zeus::camera
