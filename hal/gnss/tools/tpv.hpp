// What zeus-gnss prints: one gpsd-style TPV object per epoch, and NMEA sentences made from the
// fixes of any protocol (OEM7 -> NMEA).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "zeus/gnss/types.hpp"

namespace zeus::gnss::tool {

// Collects an epoch's fix and velocity (which may arrive after the fix, from a slower
// sentence) and hands the epoch out as one TPV when the next epoch's fix starts, or at flush().
class TpvCollector {
 public:
  using Sink = std::function<void(const GnssFix&, const GnssVelocity*)>;
  explicit TpvCollector(Sink sink) : sink_(std::move(sink)) {}
  void add(const GnssSample& sample);
  void flush();

 private:
  Sink sink_;
  std::optional<GnssFix> fix_;
  std::optional<GnssVelocity> velocity_;
};

// gpsd's TPV keys: class, mode, time (ISO 8601, ms), lat, lon, altHAE, altMSL, geoidSep, speed
// (m/s), track (degrees true), climb (m/s), eph/epv (2-sigma from the receiver's GST/OEM7 sigmas).
nlohmann::ordered_json tpv_json(const GnssFix& fix, const GnssVelocity* velocity);
// "2015-03-18T17:19:26.000Z"; empty when the fix has no date.
std::string iso_time(const GnssFix& fix);

// GGA (+ RMC when the velocity and date are known) for one epoch, each ending "\r\n".
std::string nmea_sentences(const GnssFix& fix, const GnssVelocity* velocity);

}  // namespace zeus::gnss::tool
