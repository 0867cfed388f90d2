// The walks over kLimitTable: member values in and out, range checks and their wording.
#include "zeus/safety/limit_table.hpp"

#include <charconv>
#include <cmath>
#include <type_traits>
#include <variant>

namespace zeus::safety {
namespace {

// Every relative end names a limit of its own section, so check_limit() can resolve it.
constexpr bool relative_ends_resolve() {
  for (const LimitSpec& spec : kLimitTable) {
    for (const LimitBound& end : {spec.lo, spec.hi}) {
      if (end.times.empty()) continue;
      bool found = false;
      for (const LimitSpec& other : kLimitTable) {
        found = found || (other.section == spec.section && other.key == end.times);
      }
      if (!found) return false;
    }
  }
  return true;
}
static_assert(relative_ends_resolve(), "a range end names a limit the table does not have");

std::string number(double value) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, res.ptr);
}

// "1.4 * steer_ratio", "-accel_min_mps2", "brake_decel_max_mps2", or the constant.
std::string end_text(const LimitBound& end) {
  if (end.times.empty()) return number(end.value);
  const std::string name(end.times);
  if (end.value == 1.0) return name;
  if (end.value == -1.0) return "-" + name;
  return number(end.value) + " * " + name;
}

// An end in the profile's unit, a relative one from the other limit's value.
double end_value(const LimitSpec& spec, const LimitBound& end, const LimitValues& values) {
  if (end.times.empty()) return end.value;
  const std::size_t other = *find_limit(spec.section, end.times);  // static_assert above
  return end.value * values[other] / kLimitTable[other].to_member;
}

std::string with_unit(const std::string& text, std::string_view unit) {
  return unit.empty() ? text : text + " " + std::string(unit);
}

}  // namespace

LimitValues limit_values(const Limits& limits) {
  LimitValues values{};
  for (std::size_t i = 0; i < kLimitCount; ++i) {
    std::visit([&](auto member) { values[i] = static_cast<double>(limits.*member); },
               kLimitTable[i].field);
  }
  return values;
}

void set_limits(const LimitValues& values, Limits& limits) {
  for (std::size_t i = 0; i < kLimitCount; ++i) {
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(limits.*member)>;
          if constexpr (std::is_same_v<T, double>) {
            limits.*member = values[i];
          } else {
            limits.*member = static_cast<T>(std::llround(values[i]));
          }
        },
        kLimitTable[i].field);
  }
}

std::optional<std::size_t> find_limit(std::string_view section, std::string_view key) {
  for (std::size_t i = 0; i < kLimitCount; ++i) {
    if (kLimitTable[i].section == section && kLimitTable[i].key == key) return i;
  }
  return std::nullopt;
}

std::string range_text(const LimitSpec& spec) {
  return std::string(spec.lo.open ? "(" : "[") + end_text(spec.lo) + ", " + end_text(spec.hi) +
         (spec.hi.open ? ")" : "]");
}

dbc::Result<void> check_limit(std::size_t index, const LimitValues& values) {
  const LimitSpec& spec = kLimitTable[index];
  const double value = values[index];
  const double lo = end_value(spec, spec.lo, values);
  const double hi = end_value(spec, spec.hi, values);
  // Compared in the member's unit, where the core uses the value.
  const double lo_member = lo * spec.to_member;
  const double hi_member = hi * spec.to_member;
  const bool lo_ok = spec.lo.open ? value > lo_member : value >= lo_member;
  const bool hi_ok = spec.hi.open ? value < hi_member : value <= hi_member;
  if (std::isfinite(value) && lo_ok && hi_ok) return {};
  std::string range = range_text(spec);
  if (!spec.lo.times.empty() || !spec.hi.times.empty()) {
    range += " = " + std::string(spec.lo.open ? "(" : "[") + number(lo) + ", " + number(hi) +
             (spec.hi.open ? ")" : "]");
  }
  return dbc::Error{with_unit(number(value / spec.to_member), spec.unit) + " is outside " +
                    with_unit(range, spec.unit)};
}

std::string limit_name(const LimitSpec& spec) {
  std::string name = std::string(spec.section) + "." + std::string(spec.key);
  if (spec.member != spec.key) name += " (Limits::" + std::string(spec.member) + ")";
  return name;
}

}  // namespace zeus::safety
