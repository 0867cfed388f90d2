#include "zeus/gnss/nmea_assembler.hpp"

#include <cmath>
#include <numbers>

namespace zeus::gnss {
namespace {

constexpr std::int64_t kDayNs = 86'400'000'000'000;
constexpr double kKnotsToMps = 1852.0 / 3600.0;
constexpr double kDegToRad = std::numbers::pi / 180.0;

// UTC nanoseconds since 1970 fit an int64 until April 2262. A ZDA can carry any four-digit year
// (corrupt or hostile input with a valid checksum): such a date is ignored, never overflowed.
bool representable(const nmea::Date& d) {
  return d.valid() && d.year >= 1970 && d.year <= 2261;
}

FixType from_gga_quality(int q) {
  switch (q) {
    case 1:
    case 3:
      return FixType::kAutonomous;
    case 2:
      return FixType::kDifferential;
    case 4:
      return FixType::kRtkFixed;
    case 5:
      return FixType::kRtkFloat;
    case 6:
      return FixType::kDeadReckoning;
    case 7:
      return FixType::kFixedPosition;
    case 8:
      return FixType::kSimulated;
    case 9:
      return FixType::kSbas;
    default:
      return FixType::kNone;
  }
}

FixType from_mode_letter(char c) {
  switch (c) {
    case 'A':
      return FixType::kAutonomous;
    case 'D':
      return FixType::kDifferential;
    case 'E':
      return FixType::kDeadReckoning;
    case 'F':
      return FixType::kRtkFloat;
    case 'R':
      return FixType::kRtkFixed;
    case 'P':
      return FixType::kPpp;
    case 'M':
      return FixType::kFixedPosition;
    case 'S':
      return FixType::kSimulated;
    default:
      return FixType::kNone;
  }
}

std::int64_t sentence_tod(const nmea::Body& body) {
  return std::visit(
      [](const auto& m) -> std::int64_t {
        if constexpr (requires { m.utc; }) {
          return m.utc.time_of_day_ns;
        } else {
          return -1;
        }
      },
      body);
}

}  // namespace

void NmeaAssembler::add(const nmea::Sentence& sentence, std::int64_t stamp_ns, const Sink& sink) {
  const std::string type(nmea::type_name(sentence.body));
  const std::int64_t tod = sentence_tod(sentence.body);
  if (tod >= 0 && tod != epoch_tod_ns_) {
    if (epoch_tod_ns_ >= 0 && !last_type_.empty()) cycle_end_ = last_type_;
    start_epoch(tod, sink);
  }
  stamp_ns_ = stamp_ns;
  merge(sentence);
  last_type_ = type;
  if (const auto* hdt = std::get_if<nmea::Hdt>(&sentence.body);
      hdt && std::isfinite(hdt->heading_deg)) {
    GnssHeading h;
    h.stamp_ns = stamp_ns;
    h.utc_ns = utc_ns();
    h.heading_rad = hdt->heading_deg * kDegToRad;
    if (sink) sink(h);
  }
  if (const auto* zda = std::get_if<nmea::Zda>(&sentence.body);
      zda && representable(zda->date) && zda->utc.valid()) {
    GnssTime t;
    t.stamp_ns = stamp_ns;
    t.utc_ns = days_from_civil(zda->date.year, zda->date.month, zda->date.day) * kDayNs +
               zda->utc.time_of_day_ns;
    t.valid = true;
    if (sink) sink(t);
  }
  if (!published_ && has_position_ && type == cycle_end_) {
    publish(sink);
  } else if (published_ && !velocity_published_ && std::isfinite(velocity_.speed_mps)) {
    // A slower sentence (1 Hz RMC on a 10 Hz GGA receiver) after the epoch was published:
    // its speed and course still go out, as a velocity of the same epoch.
    velocity_published_ = true;
    if (sink) sink(current_velocity());
  }
}

void NmeaAssembler::flush(const Sink& sink) {
  if (!published_ && has_position_) publish(sink);
}

void NmeaAssembler::start_epoch(std::int64_t time_of_day_ns, const Sink& sink) {
  if (!published_ && has_position_) publish(sink);
  epoch_tod_ns_ = time_of_day_ns;
  published_ = false;
  velocity_published_ = false;
  has_position_ = false;
  gll_position_ = false;
  simulated_ = false;
  fix_ = GnssFix{};
  velocity_ = GnssVelocity{};
  gsa_mode_ = 0;
  gga_quality_ = -1;
  gga_too_few_ = false;
  status_active_ = -1;
}

std::int64_t NmeaAssembler::utc_ns() const {
  if (epoch_tod_ns_ < 0) return 0;
  if (!date_.valid()) return epoch_tod_ns_;
  std::int64_t days = days_from_civil(date_.year, date_.month, date_.day);
  // The date was read earlier in the day than this epoch's time only across midnight.
  if (date_tod_ns_ >= 0 && epoch_tod_ns_ + kDayNs / 2 < date_tod_ns_) ++days;
  return days * kDayNs + epoch_tod_ns_;
}

void NmeaAssembler::merge(const nmea::Sentence& s) {
  auto set_position = [&](double lat, double lon) {
    if (!std::isfinite(lat) || !std::isfinite(lon)) return;
    fix_.lat_deg = lat;
    fix_.lon_deg = lon;
    has_position_ = true;
  };
  auto set_date = [&](const nmea::Date& d, nmea::Utc utc) {
    if (!representable(d)) return;
    date_ = d;
    date_tod_ns_ = utc.time_of_day_ns;
  };
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, nmea::Gga>) {
          gga_quality_ = m.quality;
          if (m.quality == 8) simulated_ = true;
          // One GGA per constellation (GLGGA with 2 satellites) is no fix on its own.
          gga_too_few_ = m.satellites >= 0 && m.satellites < 3;
          if (m.quality > 0) set_position(m.lat_deg, m.lon_deg);
          fix_.type = from_gga_quality(m.quality);
          fix_.satellites_used = m.satellites;
          if (std::isfinite(m.hdop)) fix_.hdop = m.hdop;
          if (m.quality > 0) {
            fix_.alt_msl_m = m.alt_msl_m;
            fix_.geoid_sep_m = m.geoid_sep_m;
          }
          fix_.diff_age_s = m.diff_age_s;
        } else if constexpr (std::is_same_v<T, nmea::Gns>) {
          const bool any_fix = m.mode.find_first_not_of('N') != std::string::npos;
          if (m.mode.find('S') != std::string::npos) simulated_ = true;
          if (any_fix) {
            set_position(m.lat_deg, m.lon_deg);
            fix_.alt_msl_m = m.alt_msl_m;
            fix_.geoid_sep_m = m.geoid_sep_m;
            if (fix_.type == FixType::kNone)
              fix_.type = from_mode_letter(m.mode.empty() ? 'N' : m.mode[0]);
          }
          if (gga_quality_ < 0) gga_quality_ = any_fix ? 1 : 0;
          fix_.satellites_used = m.satellites;
          if (std::isfinite(m.hdop)) fix_.hdop = m.hdop;
        } else if constexpr (std::is_same_v<T, nmea::Rmc>) {
          status_active_ = m.active ? 1 : 0;
          if (m.mode == 'S') simulated_ = true;
          if (m.active) {
            set_position(m.lat_deg, m.lon_deg);
            if (fix_.type == FixType::kNone) {
              fix_.type = m.mode != 0 ? from_mode_letter(m.mode) : FixType::kAutonomous;
            }
            velocity_.speed_mps = m.speed_knots * kKnotsToMps;
            velocity_.course_rad = m.course_deg * kDegToRad;
          }
          set_date(m.date, m.utc);
        } else if constexpr (std::is_same_v<T, nmea::Gll>) {
          if (status_active_ < 0) status_active_ = m.active ? 1 : 0;
          if (m.mode == 'S') simulated_ = true;
          // The position where no richer sentence gave one. It shows in current() as gpsd shows
          // it, but an epoch with nothing but GLL is never published as a fix.
          if (m.active && !has_position_ && std::isfinite(m.lat_deg) && std::isfinite(m.lon_deg)) {
            fix_.lat_deg = m.lat_deg;
            fix_.lon_deg = m.lon_deg;
            gll_position_ = true;
            if (fix_.type == FixType::kNone) {
              fix_.type = m.mode != 0 ? from_mode_letter(m.mode) : FixType::kAutonomous;
            }
          }
        } else if constexpr (std::is_same_v<T, nmea::Vtg>) {
          if (m.mode == 'S') simulated_ = true;
          if (std::isfinite(m.speed_knots))
            velocity_.speed_mps = m.speed_knots * kKnotsToMps;
          else if (std::isfinite(m.speed_kmh))
            velocity_.speed_mps = m.speed_kmh / 3.6;
          if (std::isfinite(m.course_true_deg))
            velocity_.course_rad = m.course_true_deg * kDegToRad;
        } else if constexpr (std::is_same_v<T, nmea::Gsa>) {
          // Multi-constellation receivers send one GSA per system; the mode is shared.
          if (m.fix_mode > 0) gsa_mode_ = m.fix_mode;
          if (std::isfinite(m.pdop)) fix_.pdop = m.pdop;
          if (std::isfinite(m.hdop)) fix_.hdop = m.hdop;
          if (std::isfinite(m.vdop)) fix_.vdop = m.vdop;
        } else if constexpr (std::is_same_v<T, nmea::Gst>) {
          if (std::isfinite(m.lon_sigma_m))
            fix_.covariance_enu_m2[0] = m.lon_sigma_m * m.lon_sigma_m;
          if (std::isfinite(m.lat_sigma_m))
            fix_.covariance_enu_m2[4] = m.lat_sigma_m * m.lat_sigma_m;
          if (std::isfinite(m.alt_sigma_m))
            fix_.covariance_enu_m2[8] = m.alt_sigma_m * m.alt_sigma_m;
        } else if constexpr (std::is_same_v<T, nmea::Zda>) {
          set_date(m.date, m.utc);
        }
      },
      s.body);
}

GnssFix NmeaAssembler::current() const {
  GnssFix f = fix_;
  f.stamp_ns = stamp_ns_;
  f.utc_ns = utc_ns();
  f.utc_has_date = date_.valid() && epoch_tod_ns_ >= 0;
  if (std::isfinite(f.alt_msl_m) && std::isfinite(f.geoid_sep_m)) {
    f.alt_hae_m = f.alt_msl_m + f.geoid_sep_m;
  }
  // gpsd's "mode": GSA says it outright; otherwise a position with altitude is 3D.
  const bool no_fix =
      gga_quality_ == 0 || gga_too_few_ || (gga_quality_ < 0 && status_active_ == 0);
  // A simulated solution, or one RMC/GLL calls invalid (status V), is never a fix.
  const bool invalid = simulated_ || status_active_ == 0;
  const bool positioned = has_position_ || gll_position_;
  if (invalid) {
    f.dimension = 1;
  } else if (positioned && gsa_mode_ > 0) {
    f.dimension = static_cast<std::uint8_t>(gsa_mode_);
  } else if (!positioned || no_fix) {
    f.dimension = 1;
  } else {
    f.dimension = std::isfinite(f.alt_msl_m) ? 3 : 2;
  }
  if (f.dimension < 2) f.type = FixType::kNone;
  if (f.dimension < 3) f.alt_msl_m = f.alt_hae_m = kUnknown;
  return f;
}

GnssVelocity NmeaAssembler::current_velocity() const {
  GnssVelocity v = velocity_;
  v.stamp_ns = stamp_ns_;
  v.utc_ns = utc_ns();
  if (std::isfinite(v.speed_mps) && std::isfinite(v.course_rad)) {
    v.east_mps = v.speed_mps * std::sin(v.course_rad);
    v.north_mps = v.speed_mps * std::cos(v.course_rad);
  }
  return v;
}

void NmeaAssembler::publish(const Sink& sink) {
  published_ = true;
  if (!sink) return;
  sink(current());
  if (std::isfinite(velocity_.speed_mps)) sink(current_velocity());
}

}  // namespace zeus::gnss
