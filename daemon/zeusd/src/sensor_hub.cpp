#include "zeus/daemon/sensor_hub.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>

#include "zeus/daemon/daemon.hpp"
#include "zeus/daemon/event_loop.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/interface/text.hpp"

namespace zeus::daemon {

namespace {
// Workers publish up to ~30 MB/s (an HDL-64E); below the control thread they can only delay
// their own stream (bounded queues, drops counted), never a tick.
constexpr int kWorkerNiceIncrement = 5;
}  // namespace

SensorHub::~SensorHub() {
  stop();
}

void SensorHub::start(const DaemonConfig& config, link::DaemonLink* link) {
  const auto stall_ns = static_cast<std::int64_t>(config.driver_stall_timeout_s * 1e9);
  control_period_ns_ = config.control_period_ns();
  for (std::size_t i = 0; i < config.drivers.size(); ++i) {
    const DriverConfig& driver = config.drivers[i];
    std::unique_ptr<Driver> adapter;
    try {
      switch (driver.kind) {
        case DriverKind::kGnss:
          adapter = make_gnss_adapter(driver, link);
          break;
        case DriverKind::kLidar:
          adapter = make_lidar_adapter(driver, link);
          break;
        case DriverKind::kCamera:
          adapter = make_camera_adapter(driver, link);
          break;
      }
    } catch (const std::exception& e) {
      throw StartupError(fmt::format("{}: key 'drivers[{}]' ({} '{}'): {}", config.source.string(),
                                     i, to_string(driver.kind), driver.name, e.what()));
    }
    workers_.push_back(
        std::make_unique<DriverWorker>(std::move(adapter), stall_ns, kWorkerNiceIncrement));
    reported_.push_back(hal::HealthStatus::kDead);
    spdlog::info("driver_started name={} kind={} uri={} expected_rate_hz={} reaction={}",
                 driver.name, to_string(driver.kind), driver.uri, driver.expected_rate_hz,
                 safety::to_string(driver.reaction));
  }
  for (auto& worker : workers_) worker->start();
}

std::vector<hal::DriverHealth> SensorHub::snapshot(std::int64_t now_ns, StepLog& log) {
  std::vector<hal::DriverHealth> health;
  health.reserve(workers_.size());
  for (std::size_t i = 0; i < workers_.size(); ++i) {
    health.push_back(workers_[i]->snapshot(now_ns, control_period_ns_));
    const hal::DriverHealth& h = health.back();
    if (h.status == reported_[i]) continue;
    // age_ms: the newest sample's age now, as the control step first sees the new status — an
    // upper bound of the fault's latency (a worker's verdict can be newer than the step's
    // start when the control thread was preempted in between).
    const double age_ms =
        h.last_sample_ns == 0
            ? -1.0
            : static_cast<double>(std::max(now_ns, hal::monotonic_ns()) - h.last_sample_ns) / 1e6;
    const auto text = fmt::format(
        "driver_health name={} status={} previous={} age_ms={:.1f} expected_rate_hz={} "
        "samples={} errors={} drops={} detail=\"{}\"",
        h.name, hal::to_string(h.status), hal::to_string(reported_[i]), age_ms, h.expected_rate_hz,
        h.samples, h.errors, h.drops, interface::printable(h.detail));
    if (h.status == hal::HealthStatus::kOk) {
      log.info("{}", text);
    } else {
      log.warn("{}", text);
    }
    reported_[i] = h.status;
  }
  return health;
}

void SensorHub::stop() {
  for (auto& worker : workers_) worker->stop();
}

}  // namespace zeus::daemon
