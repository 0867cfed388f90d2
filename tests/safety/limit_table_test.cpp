// The limit table itself: values in and out of Limits, lookups, the range wording, and that each
// key's unit suffix says the unit it is written in.
#include "zeus/safety/limit_table.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <variant>

namespace zeus::safety::test {
namespace {

TEST(LimitTable, ValuesRoundTripThroughLimits) {
  const Limits defaults;
  Limits changed;
  changed.wheelbase_m = 1.0;
  changed.command_timeout_ns = 1;
  changed.feedback_lag_periods = 1;
  changed.propulsion_min_mps2 = 0.0;
  set_limits(limit_values(defaults), changed);
  EXPECT_EQ(limit_values(changed), limit_values(defaults));
  EXPECT_EQ(changed.wheelbase_m, defaults.wheelbase_m);
  EXPECT_EQ(changed.command_timeout_ns, defaults.command_timeout_ns);
  EXPECT_EQ(changed.feedback_lag_periods, defaults.feedback_lag_periods);
  EXPECT_EQ(changed.propulsion_min_mps2, defaults.propulsion_min_mps2);
}

TEST(LimitTable, WholeMembersAreRoundedAndProfileUnitsConvert) {
  auto values = limit_values(Limits{});
  const auto timeout = *find_limit("limits", "command_timeout_ms");
  const auto lag = *find_limit("limits", "feedback_lag_periods");
  const auto park = *find_limit("limits", "park_after_standstill_s");
  values[timeout] = 150.0 * kLimitTable[timeout].to_member + 0.4;
  values[lag] = 11.6;
  values[park] = 2.5 * kLimitTable[park].to_member;
  Limits limits;
  set_limits(values, limits);
  EXPECT_EQ(limits.command_timeout_ns, 150 * kMillisecond);
  EXPECT_EQ(limits.feedback_lag_periods, 12);
  EXPECT_EQ(limits.park_after_standstill_ns, 2'500'000'000);
}

TEST(LimitTable, FindsByProfileSectionAndKey) {
  const auto floor = find_limit("longitudinal", "propulsion_min_mps2");
  ASSERT_TRUE(floor.has_value());
  EXPECT_EQ(kLimitTable[*floor].member, "propulsion_min_mps2");
  EXPECT_FALSE(find_limit("limits", "propulsion_min_mps2").has_value());  // not its section
  EXPECT_FALSE(find_limit("limits", "command_timeout_ns").has_value());   // the member, not a key
  EXPECT_EQ(kLimitTable[*find_limit("limits", "command_timeout_ms")].member, "command_timeout_ns");
}

TEST(LimitTable, RangesReadAsTheDocsWriteThem) {
  const auto range = [](const char* key) {
    return range_text(kLimitTable[*find_limit("limits", key)]);
  };
  EXPECT_EQ(range("command_timeout_ms"), "(0, 10000]");
  EXPECT_EQ(range("accel_min_mps2"), "[-20, 0)");
  EXPECT_EQ(range("steer_angle_max_rad"), "(0, 1.4 * steer_ratio]");
  EXPECT_EQ(range("overspeed_decel_mps2"), "[0, -accel_min_mps2]");
  EXPECT_EQ(range("slow_speed_mps"), "(0, speed_max_mps]");
  EXPECT_EQ(limit_name(kLimitTable[*find_limit("limits", "command_timeout_ms")]),
            "limits.command_timeout_ms (Limits::command_timeout_ns)");
  EXPECT_EQ(limit_name(kLimitTable[*find_limit("limits", "wheelbase_m")]), "limits.wheelbase_m");
}

// The error text, or "ok": a check that passes where it should not fails the comparison.
std::string problem_of(const zeus::dbc::Result<void>& r) {
  return r ? std::string("ok") : r.error_message();
}

TEST(LimitTable, EndsAreInclusiveOrExclusiveAsWritten) {
  auto values = limit_values(Limits{});
  const auto accel_min = *find_limit("limits", "accel_min_mps2");
  values[accel_min] = -20.0;  // [-20, ...
  EXPECT_TRUE(check_limit(accel_min, values).ok());
  values[accel_min] = 0.0;  // ..., 0)
  EXPECT_EQ(problem_of(check_limit(accel_min, values)), "0 m/s^2 is outside [-20, 0) m/s^2");
  const auto timeout = *find_limit("limits", "command_timeout_ms");
  values[timeout] = 10000.0 * kLimitTable[timeout].to_member;  // ..., 10000]
  EXPECT_TRUE(check_limit(timeout, values).ok());
  values[timeout] += 1.0;  // one nanosecond more
  EXPECT_EQ(problem_of(check_limit(timeout, values)), "10000.000001 ms is outside (0, 10000] ms");
}

// Units in names: what a key ends with is the unit the table reads it in.
TEST(LimitTable, EachKeysSuffixIsItsUnitAndEachMemberIsListedOnce) {
  const std::pair<std::string_view, std::string_view> suffixes[] = {
      {"_mps2", "m/s^2"}, {"_mps3", "m/s^3"}, {"_mps", "m/s"},
      {"_rad", "rad"},    {"_ms", "ms"},      {"_s", "s"},
      {"_nm", "Nm"},      {"_m", "m"},        {"_periods", "periods"},
  };
  std::set<std::string> members;
  for (const LimitSpec& spec : kLimitTable) {
    std::string_view expected;  // no suffix: a ratio or a fraction
    for (const auto& [suffix, unit] : suffixes) {
      if (spec.key.size() > suffix.size() && spec.key.ends_with(suffix)) {
        expected = unit;
        break;
      }
    }
    EXPECT_EQ(spec.unit, expected) << spec.key;
    EXPECT_TRUE(members.insert(std::string(spec.member)).second) << spec.member;
    // Whole-number keys are the integer members; a time in seconds may be fractional.
    const bool integer_member = !std::holds_alternative<double Limits::*>(spec.field);
    EXPECT_EQ(spec.whole, integer_member && spec.unit != "s") << spec.key;
  }
}

}  // namespace
}  // namespace zeus::safety::test
