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

// The receiver's solution this epoch: what the quality fields (GGA quality, RMC status and
// mode, OEM7 solution and position types) and the reported sigmas say.
enum class FixKind : std::uint8_t { kNone, kSingle, kFloat, kRtkFixed };
const char* to_string(FixKind kind);

struct Solution {
  FixKind kind = FixKind::kRtkFixed;
  double sigma_m = 0.02;  // horizontal, as reported (GST, BESTPOS)
  int satellites = 14;
  double hdop = 0.8;
};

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
  // utc_ns: receiver time of this epoch. An RTK fixed solution with the options' sigma,
  // satellites and HDOP.
  std::vector<std::uint8_t> epoch(const TrajectoryPoint& p, std::int64_t utc_ns);
  // The same with the given solution (kNone: no position in the sentences/logs).
  std::vector<std::uint8_t> epoch(const TrajectoryPoint& p, std::int64_t utc_ns,
                                  const Solution& solution);

 private:
  std::vector<std::uint8_t> nmea(const TrajectoryPoint& p, std::int64_t utc_ns,
                                 const Solution& s) const;
  std::vector<std::uint8_t> oem7(const TrajectoryPoint& p, std::int64_t utc_ns, const Solution& s);
  EmitterOptions options_;
  std::uint16_t sequence_ = 0;
};

}  // namespace zeus::gnss_sim
