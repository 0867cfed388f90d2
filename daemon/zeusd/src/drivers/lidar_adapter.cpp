// Velodyne -> rt/.../points. The hal driver keeps its own reading thread (it must never miss a
// UDP packet while a cloud is being published); the worker pops whole revolutions and publishes
// them zero-copy, so a 2 MB cloud costs the worker, never the control thread.
#include "zeus/daemon/sensor_hub.hpp"
#include "zeus/daemon/sensor_messages.hpp"
#include "zeus/lidar/calibration.hpp"
#include "zeus/lidar/lidar_driver.hpp"
#include "zeus/link/daemon_link.hpp"

namespace zeus::daemon {
namespace {

lidar::LidarDriverConfig driver_config(const DriverConfig& config) {
  lidar::LidarDriverConfig c;
  c.name = config.name;
  c.source = config.uri;
  c.expected_rate_hz = config.expected_rate_hz;
  if (config.lidar.model != "auto") c.scanner.model = lidar::parse_model(config.lidar.model);
  if (!config.lidar.calibration.empty()) {
    c.scanner.calibration = lidar::load_calibration(config.lidar.calibration);
  }
  c.scanner.cut_azimuth_deg = config.lidar.cut_azimuth_deg;
  c.scanner.decoder.returns =
      lidar::parse_return_filter(config.lidar.return_mode).value_or(lidar::ReturnFilter::kAll);
  return c;
}

class LidarAdapter final : public Driver {
 public:
  LidarAdapter(const DriverConfig& config, link::DaemonLink* link)
      : config_(config), link_(link), driver_(driver_config(config)) {
    driver_.start();
  }
  ~LidarAdapter() override { driver_.stop(); }

  const std::string& name() const override { return config_.name; }

  void poll(std::chrono::milliseconds timeout) override {
    const lidar::CloudPtr cloud = driver_.pop(timeout);
    if (!cloud || !link_ || !link_->point_cloud_read(config_.name)) return;
    to_point_cloud(*cloud, config_.frame_id, message_);
    link_->publish_point_cloud(config_.name, message_.message);
  }

  hal::DriverHealth health(std::int64_t now_ns) const override { return driver_.health(now_ns); }

 private:
  DriverConfig config_;
  link::DaemonLink* link_;
  lidar::LidarDriver driver_;
  PointCloudMessage message_;
};

}  // namespace

std::unique_ptr<Driver> make_lidar_adapter(const DriverConfig& config, link::DaemonLink* link) {
  return std::make_unique<LidarAdapter>(config, link);
}

}  // namespace zeus::daemon
