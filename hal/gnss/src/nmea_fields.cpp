#include "nmea_fields.hpp"

#include <charconv>
#include <cmath>

namespace zeus::gnss::nmea::detail {
namespace {

bool parse_double(std::string_view s, double& out) {
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc{} && ptr == s.data() + s.size() && std::isfinite(out);
}

bool parse_unsigned(std::string_view s, int& out) {
  if (s.empty() || s[0] == '-') return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc{} && ptr == s.data() + s.size();
}

}  // namespace

void Fields::fail(std::size_t i, const char* what, const char* expected) const {
  throw FieldError(std::string(type_) + " field " + std::to_string(i + 1) + " (" + what + "): '" +
                   std::string(raw(i)) + "' " + expected);
}

double Fields::number(std::size_t i, const char* what) const {
  if (empty(i)) return kUnknown;
  double v = 0;
  if (!parse_double(raw(i), v)) fail(i, what, "is not a number");
  return v;
}

int Fields::integer(std::size_t i, const char* what, int fallback) const {
  if (empty(i)) return fallback;
  int v = 0;
  if (!parse_unsigned(raw(i), v)) fail(i, what, "is not an integer");
  return v;
}

int Fields::signed_integer(std::size_t i, const char* what, int fallback) const {
  if (empty(i)) return fallback;
  std::string_view s = raw(i);
  const bool negative = s[0] == '-';
  if (s[0] == '-' || s[0] == '+') s.remove_prefix(1);
  int v = 0;
  if (!parse_unsigned(s, v)) fail(i, what, "is not an integer");
  return negative ? -v : v;
}

char Fields::letter(std::size_t i, const char* what, std::string_view allowed) const {
  if (empty(i)) return 0;
  if (raw(i).size() != 1 || allowed.find(raw(i)[0]) == std::string_view::npos) {
    fail(i, what, "is not one of the allowed letters");
  }
  return raw(i)[0];
}

double Fields::angle(std::size_t value, std::size_t hemisphere, bool latitude) const {
  const char* what = latitude ? "latitude" : "longitude";
  if (empty(value)) return kUnknown;
  double v = 0;
  if (!parse_double(raw(value), v) || v < 0) fail(value, what, "is not ddmm.mmmm");
  const double degrees = std::floor(v / 100.0);
  const double minutes = v - degrees * 100.0;
  if (minutes >= 60.0 || degrees > (latitude ? 90.0 : 180.0)) fail(value, what, "is out of range");
  const char hemi = letter(hemisphere, latitude ? "N/S" : "E/W", latitude ? "NS" : "EW");
  if (hemi == 0) fail(hemisphere, latitude ? "N/S" : "E/W", "is missing");
  const double deg = degrees + minutes / 60.0;
  return (hemi == 'S' || hemi == 'W') ? -deg : deg;
}

Utc Fields::utc(std::size_t i) const {
  if (empty(i)) return {};
  const auto s = raw(i);
  int hh = 0;
  int mm = 0;
  double ss = 0;
  if (s.size() < 6 || !parse_unsigned(s.substr(0, 2), hh) || !parse_unsigned(s.substr(2, 2), mm) ||
      !parse_double(s.substr(4), ss) || hh > 23 || mm > 59 || ss < 0 || ss >= 61) {
    fail(i, "UTC time", "is not hhmmss.ss");
  }
  return Utc{(static_cast<std::int64_t>(hh) * 3600 + mm * 60) * 1'000'000'000 +
             std::llround(ss * 1e9)};
}

Date Fields::date_ddmmyy(std::size_t i) const {
  if (empty(i)) return {};
  const auto s = raw(i);
  int dd = 0;
  int mo = 0;
  int yy = 0;
  if (s.size() != 6 || !parse_unsigned(s.substr(0, 2), dd) || !parse_unsigned(s.substr(2, 2), mo) ||
      !parse_unsigned(s.substr(4, 2), yy) || dd < 1 || dd > 31 || mo < 1 || mo > 12) {
    fail(i, "date", "is not ddmmyy");
  }
  // Two-digit years: 80..99 are 1980s/90s (GPS began in 1980), the rest this century.
  return Date{yy >= 80 ? 1900 + yy : 2000 + yy, static_cast<unsigned>(mo),
              static_cast<unsigned>(dd)};
}

}  // namespace zeus::gnss::nmea::detail
