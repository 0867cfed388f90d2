// Joins the sensor's microseconds-past-the-hour clock with absolute UTC. A reference pairs one
// sensor reading with a UTC instant (from a position packet's $GPRMC, or from the GNSS driver);
// every later timestamp is that UTC plus the sensor-clock delta, wrapped across the hour.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "zeus/lidar/packet.hpp"
#include "zeus/lidar/point_cloud.hpp"

namespace zeus::lidar {

class TimeJoiner {
 public:
  // With PPS locked the sensor clock *is* UTC past the hour: only the hour is taken from
  // `utc_ns`. Without PPS the sensor clock is offset to `utc_ns` as given.
  void set_gnss_reference(std::uint32_t sensor_us, std::int64_t utc_ns, bool pps_locked);
  // Uses the packet's $GPRMC if valid; returns false (with `error`) if it carries none.
  bool on_position_packet(const PositionPacket& packet, std::string* error = nullptr);
  // Absolute UTC of a sensor timestamp. Without a GNSS reference the first call anchors the
  // sensor clock to `host_utc_ns` (re-anchored if they drift apart by more than 0.5 s).
  std::int64_t to_utc_ns(std::uint32_t sensor_us, std::int64_t host_utc_ns);
  // UTC of a sensor timestamp under the current reference, without re-anchoring; nullopt
  // before any reference exists.
  std::optional<std::int64_t> utc_of(std::uint32_t sensor_us) const;
  TimeSource source() const { return source_; }

 private:
  std::optional<std::uint32_t> reference_us_;
  std::int64_t reference_utc_ns_ = 0;
  TimeSource source_ = TimeSource::kHost;
};

// Sensor-clock difference a - b in microseconds, wrapped into [-30 min, +30 min).
std::int64_t wrapped_delta_us(std::uint32_t a_us, std::uint32_t b_us);

}  // namespace zeus::lidar
