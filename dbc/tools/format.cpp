#include "format.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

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

std::string quote_label(std::string_view label) {
  const bool has_single = label.find('\'') != std::string_view::npos;
  const bool has_double = label.find('"') != std::string_view::npos;
  const char quote = has_single && !has_double ? '"' : '\'';
  std::string out(1, quote);
  for (const char c : label) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\\' || c == quote) {
      out.push_back('\\');
      out.push_back(c);
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out.push_back(c);  // UTF-8 bytes pass through, as Python 3 prints them
    }
  }
  out.push_back(quote);
  return out;
}

std::string format_value(const Signal& signal, const DecodedSignal& value, bool decode_choices) {
  const std::string_view label =
      decode_choices ? signal.choice_label(value.raw_bits) : std::string_view();
  if (!label.empty()) return quote_label(label);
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

std::string format_message(const Message& message, const DecodedSignal* values,
                           const DecodeStyle& style) {
  const bool single_line = style.single_line;
  std::string out(display_name(message));
  out += "(";
  bool first = true;
  for (std::size_t i = 0; i < message.signals.size(); ++i) {
    if (!values[i].present) continue;
    const Signal& s = message.signals[i];
    out += first ? (single_line ? "" : "\n") : (single_line ? ", " : ",\n");
    first = false;
    if (!single_line) out += "    ";
    out += display_name(s);
    out += ": " + format_value(s, values[i], style.decode_choices);
    if (!s.unit.empty()) out += " " + s.unit;
  }
  if (!single_line && !first) out += "\n";
  return out + ")";
}

namespace {

std::string_view long_symbol(const Attribute* attribute, std::string_view fallback) {
  if (attribute == nullptr) return fallback;
  const auto* text = std::get_if<std::string>(&attribute->value);
  return text == nullptr || text->empty() ? fallback : std::string_view(*text);
}

bool is_identifier(std::string_view s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

bool is_word_chars(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

bool is_letters(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalpha(static_cast<unsigned char>(c)) || c == '_';
  });
}

void prune_signal(Signal& s) {
  if (s.choices.empty()) return;
  if (s.choices.size() == 1) {
    // The longest tail after a '_' made of letters and '_' only.
    std::string& label = s.choices[0].label;
    if (!is_word_chars(label)) return;
    for (std::size_t p = label.find('_'); p != std::string::npos; p = label.find('_', p + 1)) {
      if (is_letters(std::string_view(label).substr(p + 1))) {
        label.erase(0, p + 1);
        return;
      }
    }
    return;
  }
  std::string_view common = s.choices[0].label;
  for (const Choice& c : s.choices) {
    std::size_t n = 0;
    while (n < common.size() && n < c.label.size() && common[n] == c.label[n]) ++n;
    common = common.substr(0, n);
  }
  // Cut at '_' boundaries, longest first, until every label stays an identifier.
  std::size_t end = common.rfind('_');
  while (end != std::string_view::npos && end > 0) {
    const std::size_t n = end + 1;
    const bool valid = std::all_of(s.choices.begin(), s.choices.end(), [&](const Choice& c) {
      return is_identifier(std::string_view(c.label).substr(n));
    });
    if (valid) {
      for (Choice& c : s.choices) c.label.erase(0, n);
      return;
    }
    end = common.rfind('_', end - 1);
  }
}

}  // namespace

std::string_view display_name(const Message& message) {
  return long_symbol(message.find_attribute("SystemMessageLongSymbol"), message.name);
}

std::string_view display_name(const Signal& signal) {
  return long_symbol(signal.find_attribute("SystemSignalLongSymbol"), signal.name);
}

void prune_choices(Database& database) {
  for (Message& m : database.messages) {
    for (Signal& s : m.signals) prune_signal(s);
  }
}

}  // namespace zeus::dbc::cli
