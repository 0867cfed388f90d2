#include "zeus/gnss/types.hpp"

#include <cmath>

namespace zeus::gnss {

const char* to_string(FixType type) {
  switch (type) {
    case FixType::kNone:
      return "none";
    case FixType::kAutonomous:
      return "autonomous";
    case FixType::kDifferential:
      return "differential";
    case FixType::kSbas:
      return "sbas";
    case FixType::kRtkFloat:
      return "rtk_float";
    case FixType::kRtkFixed:
      return "rtk_fixed";
    case FixType::kPpp:
      return "ppp";
    case FixType::kDeadReckoning:
      return "dead_reckoning";
    case FixType::kFixedPosition:
      return "fixed_position";
    case FixType::kSimulated:
      return "simulated";
  }
  return "?";
}

// Howard Hinnant's days_from_civil algorithm (public domain description, written here anew).
std::int64_t days_from_civil(int year, unsigned month, unsigned day) {
  const int y = year - (month <= 2 ? 1 : 0);
  const int era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (month + (month > 2 ? -3U : 9U)) + 2) / 5 + day - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return static_cast<std::int64_t>(era) * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

std::int64_t gps_to_utc_ns(int week, double seconds_of_week, double gps_minus_utc_s) {
  // GPS epoch 1980-01-06 is 3657 days after the Unix epoch.
  constexpr std::int64_t kGpsEpochDays = 3657;
  // Integer nanoseconds: a double of ~1.6e18 ns would lose the sub-microsecond part.
  return (kGpsEpochDays * 86'400 + static_cast<std::int64_t>(week) * 604'800) * 1'000'000'000 +
         std::llround(seconds_of_week * 1e9) - std::llround(gps_minus_utc_s * 1e9);
}

}  // namespace zeus::gnss
