#include "tpv.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "zeus/gnss/nmea.hpp"

namespace zeus::gnss::tool {
namespace {

constexpr std::int64_t kDayNs = 86'400'000'000'000;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kMpsToKnots = 3600.0 / 1852.0;

void civil(std::int64_t days, int& y, unsigned& m, unsigned& d) {
  // Howard Hinnant's days -> civil date.
  days += 719468;
  const std::int64_t era = (days >= 0 ? days : days - 146096) / 146097;
  const auto doe = static_cast<unsigned>(days - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  d = doy - (153 * mp + 2) / 5 + 1;
  m = mp < 10 ? mp + 3 : mp - 9;
  y = static_cast<int>(static_cast<std::int64_t>(yoe) + era * 400 + (m <= 2 ? 1 : 0));
}

void put_number(nlohmann::ordered_json& j, const char* key, double v) {
  if (std::isfinite(v)) j[key] = v;
}

}  // namespace

std::string iso_time(const GnssFix& fix) {
  if (!fix.utc_has_date || fix.utc_ns <= 0) return {};
  const std::int64_t days = fix.utc_ns / kDayNs;
  const std::int64_t tod_ms = (fix.utc_ns % kDayNs + 500'000) / 1'000'000;
  int y = 0;
  unsigned mo = 0, d = 0;
  civil(days, y, mo, d);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%04d-%02u-%02uT%02lld:%02lld:%02lld.%03lldZ", y, mo, d,
                static_cast<long long>(tod_ms / 3'600'000),
                static_cast<long long>(tod_ms / 60'000 % 60),
                static_cast<long long>(tod_ms / 1000 % 60), static_cast<long long>(tod_ms % 1000));
  return buf;
}

nlohmann::ordered_json tpv_json(const GnssFix& fix, const GnssVelocity* velocity) {
  nlohmann::ordered_json j;
  j["class"] = "TPV";
  j["mode"] = fix.dimension;
  if (const std::string t = iso_time(fix); !t.empty()) j["time"] = t;
  if (fix.dimension >= 2) {
    put_number(j, "lat", fix.lat_deg);
    put_number(j, "lon", fix.lon_deg);
  }
  if (fix.dimension >= 3) {
    put_number(j, "altHAE", fix.alt_hae_m);
    put_number(j, "altMSL", fix.alt_msl_m);
    put_number(j, "geoidSep", fix.geoid_sep_m);
  }
  if (velocity != nullptr) {
    put_number(j, "speed", velocity->speed_mps);
    if (std::isfinite(velocity->course_rad)) {
      double track = velocity->course_rad * kRadToDeg;
      if (track < 0) track += 360.0;
      j["track"] = track;
    }
    put_number(j, "climb", velocity->up_mps);
  }
  const auto& c = fix.covariance_enu_m2;
  if (std::isfinite(c[0]) && std::isfinite(c[4])) j["eph"] = 2.0 * std::sqrt(c[0] + c[4]);
  if (std::isfinite(c[8])) j["epv"] = 2.0 * std::sqrt(c[8]);
  return j;
}

void TpvCollector::add(const GnssSample& sample) {
  if (const auto* fix = std::get_if<GnssFix>(&sample)) {
    // Two fixes of one epoch (OEM7: INSPVA and BESTPOS at the same time): the better one.
    if (fix_ && fix->utc_ns != 0 && fix->utc_ns == fix_->utc_ns) {
      if (fix->dimension >= fix_->dimension) fix_ = *fix;
      return;
    }
    flush();
    fix_ = *fix;
  } else if (const auto* v = std::get_if<GnssVelocity>(&sample)) {
    // Belongs to the epoch being collected when it carries that epoch's time (or no time).
    if (fix_ && (v->utc_ns == 0 || fix_->utc_ns == 0 || v->utc_ns == fix_->utc_ns)) {
      velocity_ = *v;
    }
  }
}

void TpvCollector::flush() {
  if (!fix_) return;
  sink_(*fix_, velocity_ ? &*velocity_ : nullptr);
  fix_.reset();
  velocity_.reset();
}

std::string nmea_sentences(const GnssFix& fix, const GnssVelocity* velocity) {
  namespace n = nmea;
  const n::Utc utc{fix.utc_ns > 0 ? fix.utc_ns % kDayNs : -1};
  std::string out;
  n::Gga gga;
  if (utc.time_of_day_ns >= 0) gga.utc = utc;
  const bool positioned = fix.dimension >= 2;
  gga.quality = 0;
  if (positioned) {
    gga.lat_deg = fix.lat_deg;
    gga.lon_deg = fix.lon_deg;
    switch (fix.type) {
      case FixType::kDifferential:
      case FixType::kSbas:
        gga.quality = 2;
        break;
      case FixType::kRtkFixed:
        gga.quality = 4;
        break;
      case FixType::kRtkFloat:
        gga.quality = 5;
        break;
      case FixType::kDeadReckoning:
        gga.quality = 6;
        break;
      case FixType::kFixedPosition:
        gga.quality = 7;
        break;
      default:
        gga.quality = 1;
    }
    gga.alt_msl_m = fix.alt_msl_m;
    gga.geoid_sep_m = fix.geoid_sep_m;
  }
  gga.satellites = fix.satellites_used;
  gga.hdop = fix.hdop;
  gga.diff_age_s = fix.diff_age_s;
  out += n::encode({"GP", gga});
  if (velocity != nullptr && fix.utc_has_date && fix.utc_ns > 0) {
    n::Rmc rmc;
    rmc.utc = utc;
    rmc.active = positioned;
    if (positioned) {
      rmc.lat_deg = fix.lat_deg;
      rmc.lon_deg = fix.lon_deg;
    }
    rmc.speed_knots = velocity->speed_mps * kMpsToKnots;
    double course = velocity->course_rad * kRadToDeg;
    if (course < 0) course += 360.0;
    rmc.course_deg = course;
    int y = 0;
    unsigned mo = 0, d = 0;
    civil(fix.utc_ns / kDayNs, y, mo, d);
    rmc.date = n::Date{y, mo, d};
    rmc.mode = positioned ? 'A' : 'N';
    out += n::encode({"GP", rmc});
  }
  return out;
}

}  // namespace zeus::gnss::tool
