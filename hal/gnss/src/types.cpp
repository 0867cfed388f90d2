#include "zeus/gnss/types.hpp"

#include <chrono>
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

std::int64_t days_from_civil(int year, unsigned month, unsigned day) {
  using namespace std::chrono;
  return sys_days{std::chrono::year{year} / std::chrono::month{month} / std::chrono::day{day}}
      .time_since_epoch()
      .count();
}

std::int64_t utc_from_civil_ns(std::int64_t year, unsigned month, unsigned day, unsigned hour,
                               unsigned minute, std::int64_t ms) {
  if (year < kFirstUtcYear || year > kLastUtcYear || month < 1 || month > 12 || day < 1 ||
      day > 31 || hour > 23 || minute > 59 || ms < 0 || ms > 60'999)
    return 0;
  const std::int64_t days = days_from_civil(static_cast<int>(year), month, day);
  return ((days * 86'400 + hour * 3'600 + minute * 60) * 1'000 + ms) * 1'000'000;
}

namespace {
// GPS week 0 began 1980-01-06; the last week that still ends before kLastUtcYear is over.
constexpr std::int64_t kGpsEpochDays = 3657;
constexpr int kLastGpsWeek = static_cast<int>(
    (std::chrono::sys_days{std::chrono::year{kLastUtcYear + 1} / 1 / 1}.time_since_epoch().count() -
     kGpsEpochDays) /
        7 -
    1);
constexpr double kSecondsPerWeek = 604'800.0;
// Far beyond the 18 s of today, yet enough to keep the sum inside int64.
constexpr double kLargestGpsMinusUtcS = 86'400.0;
}  // namespace

std::int64_t gps_to_utc_ns(int week, double seconds_of_week, double gps_minus_utc_s) {
  if (week < 0 || week > kLastGpsWeek || !(seconds_of_week >= 0.0) ||
      !(seconds_of_week <= kSecondsPerWeek) || !(std::abs(gps_minus_utc_s) <= kLargestGpsMinusUtcS))
    return 0;
  // Integer nanoseconds: a double of ~1.6e18 ns would lose the sub-microsecond part.
  return (kGpsEpochDays * 86'400 + static_cast<std::int64_t>(week) * 604'800) * 1'000'000'000 +
         std::llround(seconds_of_week * 1e9) - std::llround(gps_minus_utc_s * 1e9);
}

}  // namespace zeus::gnss
