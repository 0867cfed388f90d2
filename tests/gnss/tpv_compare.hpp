// The one comparison of a TPV record gpsd printed with what zeus said for the same epoch, for
// the corpus tests that hold gpsd's regression logs against the assembler (gpsd_corpus_test)
// and against zeus-gnss's --json output (cli_corpus_test). What each compares differs, so the
// differences are rules, not copies.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "zeus/gnss/types.hpp"

namespace zeus::gnss::test {

// "2034-11-01T17:19:26.000Z" -> ns since 1970, -1 when it is not one.
inline std::int64_t parse_iso_ns(const std::string& s) {
  int y = 0, mo = 0, d = 0, h = 0, mi = 0;
  double sec = 0;
  if (std::sscanf(s.c_str(), "%d-%d-%dT%d:%d:%lfZ", &y, &mo, &d, &h, &mi, &sec) != 6) return -1;
  return days_from_civil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d)) *
             86'400'000'000'000 +
         (static_cast<std::int64_t>(h) * 3600 + mi * 60) * 1'000'000'000 + std::llround(sec * 1e9);
}

// gpsd moves receiver dates earlier than its build date forward by 1024-week GPS rollovers.
inline bool same_time_modulo_rollover(std::int64_t ours, std::int64_t gpsd) {
  constexpr std::int64_t kRolloverNs = 1024LL * 7 * 86'400'000'000'000;
  return (gpsd - ours) % kRolloverNs == 0;
}

// What zeus said for one epoch, in TPV terms; an absent value is one zeus did not say.
struct OurTpv {
  int mode = 0;
  std::optional<std::int64_t> time_ns;
  std::optional<double> lat, lon, alt_msl, alt_hae, speed, track;
  bool has_geoid_sep = false;  // the receiver gave its geoid separation
};

// Where the two comparisons differ.
struct TpvRules {
  // When zeus said nothing for gpsd's epoch: the mismatch text, and whether that matches when
  // gpsd had no fix either (mode below 2).
  const char* unsaid = " no TPV";
  bool unsaid_without_fix_matches = true;
  bool time = false;             // compare the time (modulo rollovers)
  bool altitude_in_2d = false;   // compare the altitude whatever gpsd's mode, not in 3D only
  bool legacy_alt_key = false;   // gpsd's older "alt" when there is no "altMSL"
  bool hae_speed_track = false;  // compare altHAE, speed and track too
};

// Empty when they agree, else each difference as " key ours".
inline std::string tpv_differences(const nlohmann::json& gpsd, const OurTpv* ours,
                                   const TpvRules& rules) {
  const int gpsd_mode = gpsd.value("mode", 0);
  if (ours == nullptr) return rules.unsaid_without_fix_matches && gpsd_mode < 2 ? "" : rules.unsaid;
  std::string why;
  if (ours->mode != gpsd_mode) why += " mode " + std::to_string(ours->mode);
  const auto close = [&](const char* gpsd_key, const char* name, const std::optional<double>& our,
                         double tolerance) {
    if (!gpsd.contains(gpsd_key)) return;
    if (!our || !(std::fabs(*our - gpsd[gpsd_key].get<double>()) <= tolerance)) {
      char value[48] = "-";
      if (our) std::snprintf(value, sizeof value, "%.9g", *our);
      why += std::string(" ") + name + " " + value;
    }
  };
  if (rules.time && gpsd.contains("time")) {
    if (!ours->time_ns ||
        !same_time_modulo_rollover(*ours->time_ns, parse_iso_ns(gpsd["time"].get<std::string>()))) {
      why += " time " + (ours->time_ns ? std::to_string(*ours->time_ns) : std::string("-"));
    }
  }
  close("lat", "lat", ours->lat, 1e-7);
  close("lon", "lon", ours->lon, 1e-7);
  if (rules.altitude_in_2d || gpsd_mode >= 3) {
    const char* alt_key = rules.legacy_alt_key && !gpsd.contains("altMSL") ? "alt" : "altMSL";
    close(alt_key, "altMSL", ours->alt_msl, 1e-3);
  }
  if (!rules.hae_speed_track) return why;
  // Without the receiver's geoid separation gpsd takes one from its own geoid model.
  if (gpsd_mode >= 3 && ours->has_geoid_sep) close("altHAE", "altHAE", ours->alt_hae, 1e-3);
  // A speed without a track while the receiver sent a course is gpsd's own estimate from
  // consecutive positions, not what the receiver said.
  if (gpsd.contains("track") || !ours->track) close("speed", "speed", ours->speed, 1e-3);
  close("track", "track", ours->track, 1e-3);
  return why;
}

}  // namespace zeus::gnss::test
