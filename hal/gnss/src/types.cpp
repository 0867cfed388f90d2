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

namespace {
constexpr std::int64_t days_since_1970(std::chrono::year_month_day date) {
  return std::chrono::sys_days{date}.time_since_epoch().count();
}
}  // namespace

std::int64_t days_from_civil(int year, unsigned month, unsigned day) {
  return days_since_1970(std::chrono::year{year} / std::chrono::month{month} /
                         std::chrono::day{day});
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
using std::chrono::year;
constexpr std::int64_t kGpsEpochDays = days_since_1970(year{1980} / 1 / 6);  // GPS week 0
// The last GPS week that ends before the year after kLastUtcYear begins.
constexpr std::int64_t kLastGpsWeek =
    (days_since_1970(year{kLastUtcYear + 1} / 1 / 1) - kGpsEpochDays) / 7 - 1;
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
