// One epoch of receiver output for a trajectory point, in real wire bytes, produced only
// through hal/gnss's encoders (the same definitions the driver decodes with).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "zeus/gnss_sim/trajectory.hpp"

namespace zeus::gnss_sim {

enum class WireProtocol : std::uint8_t { kNmea, kOem7Binary, kOem7Ascii };
// "nmea", "oem7-binary", "oem7-ascii"; throws std::invalid_argument otherwise.
WireProtocol parse_protocol(const std::string& text);

struct EmitterOptions {
  WireProtocol protocol = WireProtocol::kNmea;
  std::string talker = "GN";
  int satellites = 14;
  double hdop = 0.8;
  double sigma_m = 0.02;  // reported horizontal sigma (RTK fixed)
  double gps_minus_utc_s = 18;
};

class Emitter {
 public:
  explicit Emitter(EmitterOptions options) : options_(std::move(options)) {}
  // utc_ns: receiver time of this epoch.
  std::vector<std::uint8_t> epoch(const TrajectoryPoint& p, std::int64_t utc_ns);

 private:
  std::vector<std::uint8_t> nmea(const TrajectoryPoint& p, std::int64_t utc_ns) const;
  std::vector<std::uint8_t> oem7(const TrajectoryPoint& p, std::int64_t utc_ns);
  EmitterOptions options_;
  std::uint16_t sequence_ = 0;
};

}  // namespace zeus::gnss_sim
