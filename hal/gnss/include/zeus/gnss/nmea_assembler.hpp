// Merges the sentences of one NMEA epoch (GGA + RMC + GSA + GST + ... sharing a time of day)
// into one GnssFix. A fix is published as soon as the epoch's last sentence type arrives —
// learnt from the stream like gpsd does — so there is no extra period of latency; before it is
// learnt, at the first sentence of the next epoch.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "zeus/gnss/nmea.hpp"
#include "zeus/gnss/types.hpp"

namespace zeus::gnss {

class NmeaAssembler {
 public:
  using Sink = std::function<void(const GnssSample&)>;

  void add(const nmea::Sentence& sentence, std::int64_t stamp_ns, const Sink& sink);
  // End of input: publishes the epoch being assembled, which no next epoch will close.
  void flush(const Sink& sink);
  // The epoch being assembled (what the newest sentences say), published or not.
  GnssFix current() const;
  GnssVelocity current_velocity() const;

 private:
  void start_epoch(std::int64_t time_of_day_ns, const Sink& sink);
  void publish(const Sink& sink);
  void merge(const nmea::Sentence& s);
  std::int64_t utc_ns() const;

  // Epoch state.
  std::int64_t epoch_tod_ns_ = -1;
  bool published_ = false;
  bool velocity_published_ = false;
  bool has_position_ = false;  // from GGA, GNS or RMC: what a published fix needs
  bool gll_position_ = false;  // from GLL alone
  bool simulated_ = false;     // GGA quality 8 or mode indicator S: never a fix
  GnssFix fix_;
  GnssVelocity velocity_;
  int gsa_mode_ = 0;
  int gga_quality_ = -1;
  bool gga_too_few_ = false;
  int status_active_ = -1;  // RMC/GLL status: 1 A, 0 V, -1 not seen
  std::int64_t stamp_ns_ = 0;
  // Carried across epochs.
  nmea::Date date_;
  std::int64_t date_tod_ns_ = -1;  // time of day the date was seen with (midnight rollover)
  std::string last_type_;
  std::string cycle_end_;
};

}  // namespace zeus::gnss
