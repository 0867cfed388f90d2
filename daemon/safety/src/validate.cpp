// Config validation: every field with a rule. The scalar limits are kLimitTable's (reported in
// the profile's key, unit and range); the rest as "field: value (rule)".
#include <charconv>
#include <cmath>

#include "steer_torque.hpp"
#include "zeus/safety/core.hpp"
#include "zeus/safety/limit_table.hpp"

namespace zeus::safety {
namespace {

std::string number(double value) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, res.ptr);
}

dbc::Error problem(const std::string& field, double value, const char* rule) {
  return {field + ": " + number(value) + " (" + rule + ")"};
}

}  // namespace

dbc::Result<void> validate(const Config& config) {
  const Limits& l = config.limits;
  // The scalar limits: their one table, in the profile's terms.
  const LimitValues values = limit_values(l);
  for (std::size_t i = 0; i < kLimitCount; ++i) {
    if (const auto r = check_limit(i, values); !r) {
      return dbc::Error{limit_name(kLimitTable[i]) + ": " + r.error_message()};
    }
  }
  if (l.health_rules.size() > kMaxHealthRules) {
    return problem("limits.health_rules (count)", static_cast<double>(l.health_rules.size()),
                   "at most 8 sensors");
  }
  if (l.steer_rate_table.empty() || l.steer_rate_table.size() > 64) {
    return problem("limits.steer_rate_table (count)",
                   static_cast<double>(l.steer_rate_table.size()), "1 to 64 points");
  }
  for (std::size_t i = 0; i < l.steer_rate_table.size(); ++i) {
    const RateBreakpoint& p = l.steer_rate_table[i];
    const std::string at = "limits.steer_rate_table[" + std::to_string(i) + "]";
    const bool increasing = i == 0 || p.speed_mps > l.steer_rate_table[i - 1].speed_mps;
    if (!std::isfinite(p.speed_mps) || p.speed_mps < 0.0 || !increasing) {
      return problem(at + ".speed_mps", p.speed_mps, "must be >= 0 and strictly increasing");
    }
    if (!std::isfinite(p.max_rate_radps) || p.max_rate_radps <= 0.0) {
      return problem(at + ".max_rate_radps", p.max_rate_radps, "must be > 0");
    }
  }
  for (std::size_t i = 0; i < l.health_rules.size(); ++i) {
    if (l.health_rules[i].sensor.empty()) {
      return dbc::Error{"limits.health_rules[" + std::to_string(i) + "].sensor: empty name"};
    }
  }
  if (config.period_ns <= 0) {
    return problem("period_ns", static_cast<double>(config.period_ns), "must be > 0");
  }
  if (config.rx.size() > kMaxRxMessages) {
    return problem("rx (count)", static_cast<double>(config.rx.size()), "at most 16 messages");
  }
  for (std::size_t i = 0; i < config.rx.size(); ++i) {
    const RxMessage& m = config.rx[i];
    const std::string at = "rx[" + std::to_string(i) + "] " + m.name;
    if (m.period_ns <= 0) {
      return problem(at + ".period_ns", static_cast<double>(m.period_ns), "must be > 0");
    }
    if (m.counter_modulo == 1) {
      return problem(at + ".counter_modulo", 1.0, "0 (no counter) or >= 2");
    }
  }
  if (config.tx_whitelist.size() > kMaxTxMessages) {
    return problem("tx_whitelist (count)", static_cast<double>(config.tx_whitelist.size()),
                   "at most 16 messages");
  }
  for (std::size_t i = 0; i < config.tx_whitelist.size(); ++i) {
    const TxMessage& m = config.tx_whitelist[i];
    const std::string at = "tx_whitelist[" + std::to_string(i) + "]";
    const auto max_id = m.extended ? dbc::CanFrame::kMaxExtendedId : dbc::CanFrame::kMaxStandardId;
    if (m.id > max_id) return problem(at + ".id", static_cast<double>(m.id), "beyond the id range");
    if (!dbc::is_valid_fd_len(m.len)) {
      return problem(at + ".len", static_cast<double>(m.len), "not a CAN (FD) length");
    }
    if (m.min_interval_ns < 0 || m.min_interval_ns > 10 * kSecond) {
      return problem(at + ".min_interval_ns", static_cast<double>(m.min_interval_ns),
                     "0 (unchecked) .. 10 s");
    }
  }
  return detail::validate_frame_rules(config);
}

}  // namespace zeus::safety
