#include "format.hpp"

#include <charconv>
#include <cmath>

namespace zeus::dbc::cli {

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, ec == std::errc() ? end : buf);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string format_value(const Signal& signal, const DecodedSignal& value) {
  const std::string_view label = signal.choice_label(value.raw_bits);
  if (!label.empty()) {
    std::string quoted(1, '\'');
    quoted.append(label);
    quoted.push_back('\'');
    return quoted;
  }
  const bool integral_scale = signal.value_type == ValueType::kInteger &&
                              signal.factor == std::floor(signal.factor) &&
                              signal.offset == std::floor(signal.offset) &&
                              std::fabs(signal.factor) < 9e15 && std::fabs(signal.offset) < 9e15;
  if (integral_scale) {
    // Exact integer arithmetic when it cannot overflow; the raw may be a full 64-bit value.
    const auto factor = static_cast<std::int64_t>(signal.factor);
    const auto offset = static_cast<std::int64_t>(signal.offset);
    if (factor == 1 && offset == 0) {
      return signal.is_signed ? std::to_string(value.raw_signed())
                              : std::to_string(value.raw_unsigned());
    }
    const bool fits = signal.is_signed || value.raw_unsigned() <= INT64_MAX;
    std::int64_t scaled = 0;
    if (fits && !__builtin_mul_overflow(value.raw_signed(), factor, &scaled) &&
        !__builtin_add_overflow(scaled, offset, &scaled)) {
      return std::to_string(scaled);
    }
  }
  return format_double(value.physical);
}

std::string format_message(const Message& message, const DecodedSignal* values, bool single_line) {
  std::string out = message.name + "(";
  bool first = true;
  for (std::size_t i = 0; i < message.signals.size(); ++i) {
    if (!values[i].present) continue;
    const Signal& s = message.signals[i];
    out += first ? (single_line ? "" : "\n") : (single_line ? ", " : ",\n");
    first = false;
    if (!single_line) out += "    ";
    out += s.name + ": " + format_value(s, values[i]);
    if (!s.unit.empty()) out += " " + s.unit;
  }
  if (!single_line && !first) out += "\n";
  return out + ")";
}

}  // namespace zeus::dbc::cli
