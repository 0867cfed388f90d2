// The sensor side of zeusd: one DriverWorker per configured driver (GNSS, LIDAR, camera), each
// adapter reading its hal driver on the worker thread and publishing on the DDS link there, so
// neither a slow device nor a 2 MB cloud can delay a control tick. The control thread only takes
// health snapshots.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "zeus/daemon/config.hpp"
#include "zeus/daemon/driver_worker.hpp"
#include "zeus/daemon/step_log.hpp"
#include "zeus/hal/health.hpp"

namespace zeus::link {
class DaemonLink;
}

namespace zeus::daemon {

// Adapters (daemon/zeusd/src/drivers): construction fails only on bad configuration (a
// calibration that does not parse, a model/calibration mismatch), never on an absent device —
// that one reports dead and is retried.
std::unique_ptr<Driver> make_gnss_adapter(const DriverConfig& config, link::DaemonLink* link);
std::unique_ptr<Driver> make_lidar_adapter(const DriverConfig& config, link::DaemonLink* link);
std::unique_ptr<Driver> make_camera_adapter(const DriverConfig& config, link::DaemonLink* link);

class SensorHub {
 public:
  SensorHub() = default;
  ~SensorHub();
  SensorHub(const SensorHub&) = delete;
  SensorHub& operator=(const SensorHub&) = delete;

  // Builds and starts every configured driver; `link` may be null (link disabled). Throws
  // StartupError naming the config file and the driver's key.
  void start(const DaemonConfig& config, link::DaemonLink* link);
  // Health of every driver now (control thread). Each change of status is logged once, into
  // `log` (the step's: written after the step).
  std::vector<hal::DriverHealth> snapshot(std::int64_t now_ns, StepLog& log);
  void stop();
  std::size_t size() const { return workers_.size(); }

 private:
  std::vector<std::unique_ptr<DriverWorker>> workers_;
  std::vector<hal::HealthStatus> reported_;
  std::int64_t control_period_ns_ = 0;  // staleness is judged one tick ahead
};

}  // namespace zeus::daemon
