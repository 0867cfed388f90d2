// zeus-lidar's one pass over a capture or a live sensor: packets through the driver's own scanner,
// plus what `info` reports about the stream itself (rate, gaps, identity, damage).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "zeus/lidar/scanner.hpp"

namespace zeus::lidar::tool {

struct StreamSummary {
  std::optional<Model> model;
  std::string identity;  // "factory byte 1205 = 0x22", from the first data packet
  std::optional<ReturnMode> return_mode;
  TimeSource time_source = TimeSource::kHost;
  ScannerStats stats;
  std::uint64_t gaps = 0;   // places where packets were lost (stats.lost_packets in total)
  double rpm = 0.0;         // from the azimuth advance over the sensor clock
  double duration_s = 0.0;  // first to last packet, capture clock
  std::string damage;       // why a capture ended early; empty if read whole
};

struct ReadLimits {
  std::uint64_t max_revolutions = 0;  // 0 = no limit
  const std::atomic<bool>* stop = nullptr;
};

// Reads `uri` (a LIDAR source URI) to its end, the limit or `stop`, handing each revolution to
// `on_cloud`. Throws SourceError when the source cannot be opened, CalibrationError when the
// configured model and calibration do not fit.
StreamSummary read_stream(const std::string& uri, const ScannerConfig& config,
                          const ReadLimits& limits,
                          const std::function<void(const PointCloud&)>& on_cloud);

}  // namespace zeus::lidar::tool
