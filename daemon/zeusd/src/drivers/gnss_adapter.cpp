// GNSS receiver -> rt/.../fix, velocity, heading, imu. The hal driver is read on the worker
// thread through its fd (no second thread); the TCP transport reconnects by itself, so a
// receiver that goes away shows as stale and comes back without a restart.
#include <poll.h>

#include <optional>

#include "zeus/daemon/sensor_hub.hpp"
#include "zeus/daemon/sensor_messages.hpp"
#include "zeus/gnss/gnss_driver.hpp"
#include "zeus/gnss/local_frame.hpp"
#include "zeus/link/daemon_link.hpp"

namespace zeus::daemon {
namespace {

class GnssAdapter final : public Driver {
 public:
  GnssAdapter(const DriverConfig& config, link::DaemonLink* link) : config_(config), link_(link) {
    if (config.gnss.origin) {
      const auto& o = *config.gnss.origin;
      gnss::LocalFrameConfig frame{o[0], o[1], o[2], config.gnss.bias_enu_m};
      biased_.emplace(frame);  // throws std::invalid_argument naming the field
      frame.bias_enu_m = {0.0, 0.0, 0.0};
      unbiased_.emplace(frame);
    }
    if (config.gnss.protocol == "nmea") only_ = gnss::Protocol::kNmea;
    if (config.gnss.protocol == "oem7") only_ = gnss::Protocol::kOem7;
  }

  const std::string& name() const override { return config_.name; }

  void poll(std::chrono::milliseconds timeout) override {
    if (!driver_) {
      gnss::GnssDriverConfig c;
      c.uri = config_.uri;
      c.name = config_.name;
      c.expected_rate_hz = config_.expected_rate_hz;
      driver_ = std::make_unique<gnss::GnssDriver>(c);  // throws if the URI cannot be opened
    }
    pollfd fd{driver_->fd(), POLLIN, 0};
    ::poll(&fd, 1, static_cast<int>(timeout.count()));
    driver_->poll_once();
    for (const auto& sample : driver_->drain())
      std::visit([&](const auto& s) { publish(s); }, sample);
  }

  hal::DriverHealth health(std::int64_t now_ns) const override {
    if (driver_) return driver_->health(now_ns);
    hal::DriverHealth h;
    h.name = config_.name;
    h.expected_rate_hz = config_.expected_rate_hz;
    h.detail = "not connected";
    return h;
  }

 private:
  bool wanted(gnss::Protocol protocol) const { return !only_ || *only_ == protocol; }

  void publish(const gnss::GnssFix& fix) {
    if (!wanted(fix.protocol) || !link_) return;
    interface::NavSatFix out = to_nav_sat_fix(fix, config_.frame_id);
    if (biased_ && fix.type != gnss::FixType::kNone) {
      // Remove the configured GNSS-minus-map bias: local ENU with it, back to geodetic without.
      const double hae = out.altitude;
      const gnss::Enu enu = biased_->to_enu(out.latitude, out.longitude, hae);
      const auto corrected = unbiased_->to_geodetic(enu);
      out.latitude = corrected[0];
      out.longitude = corrected[1];
      out.altitude = corrected[2];
    }
    link_->publish_gnss_fix(config_.name, out);
  }
  void publish(const gnss::GnssVelocity& velocity) {
    if (wanted(velocity.protocol) && link_) {
      link_->publish_gnss_velocity(config_.name, to_twist(velocity, config_.frame_id));
    }
  }
  void publish(const gnss::GnssHeading& heading) {
    if (wanted(heading.protocol) && link_) {
      link_->publish_gnss_heading(config_.name, to_heading(heading, config_.frame_id));
    }
  }
  void publish(const gnss::GnssAttitude& attitude) { attitude_ = attitude; }
  void publish(const gnss::GnssImu& imu) {
    if (wanted(gnss::Protocol::kOem7) && link_) {
      link_->publish_imu(config_.name, to_imu(imu, attitude_, config_.frame_id));
    }
  }
  void publish(const gnss::GnssTime&) {}           // stamps come with each sample
  void publish(const gnss::GnssLocalPosition&) {}  // no local frame asked of the hal driver

  DriverConfig config_;
  link::DaemonLink* link_;
  std::optional<gnss::Protocol> only_;
  std::optional<gnss::LocalFrame> biased_, unbiased_;
  std::optional<gnss::GnssAttitude> attitude_;
  std::unique_ptr<gnss::GnssDriver> driver_;
};

}  // namespace

std::unique_ptr<Driver> make_gnss_adapter(const DriverConfig& config, link::DaemonLink* link) {
  return std::make_unique<GnssAdapter>(config, link);
}

}  // namespace zeus::daemon
