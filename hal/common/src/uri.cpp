#include "zeus/hal/uri.hpp"

#include <charconv>
#include <cstdlib>

namespace zeus::hal {
namespace {

std::string expected_forms(const UriGrammar& grammar) {
  std::string out;
  for (std::size_t i = 0; i < grammar.schemes.size(); ++i) {
    if (i > 0) out += i + 1 == grammar.schemes.size() ? " or " : ", ";
    out += grammar.schemes[i].form;
  }
  return out;
}

const UriScheme* find_scheme(const UriGrammar& grammar, std::string_view name) {
  for (const UriScheme& scheme : grammar.schemes) {
    if (scheme.name == name) return &scheme;
  }
  return nullptr;
}

}  // namespace

Uri parse_uri(std::string_view text, const UriGrammar& grammar) {
  Uri uri;
  uri.kind = std::string(grammar.kind);
  uri.text = std::string(text);
  const auto colon = text.find(':');
  if (colon == std::string_view::npos || colon == 0) {
    uri.fail("no scheme; expected " + expected_forms(grammar));
  }
  uri.scheme = std::string(text.substr(0, colon));
  const UriScheme* scheme = find_scheme(grammar, uri.scheme);
  if (scheme == nullptr) {
    uri.fail("unknown scheme '" + uri.scheme + "'; expected " + expected_forms(grammar));
  }
  const auto rest = text.substr(colon + 1);
  const auto question = scheme->options ? rest.find('?') : std::string_view::npos;
  uri.rest = std::string(rest.substr(0, question));
  if (question == std::string_view::npos) return uri;
  std::string_view options = rest.substr(question + 1);
  while (true) {
    const auto amp = options.find('&');
    const auto item = options.substr(0, amp);
    const auto eq = item.find('=');
    if (eq == std::string_view::npos || eq == 0) {
      uri.fail("option '" + std::string(item) + "' is not key=value");
    }
    const auto [at, added] =
        uri.query.emplace(std::string(item.substr(0, eq)), std::string(item.substr(eq + 1)));
    if (!added) uri.fail("option '" + at->first + "' is given twice");
    if (amp == std::string_view::npos) break;
    options = options.substr(amp + 1);
  }
  return uri;
}

Authority split_authority(std::string_view text) {
  const auto colon = text.rfind(':');
  if (colon == std::string_view::npos) return {std::string(text), std::nullopt};
  return {std::string(text.substr(0, colon)), std::string(text.substr(colon + 1))};
}

std::optional<std::uint16_t> parse_port(std::string_view text) {
  unsigned value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc{} || ptr != text.data() + text.size() || value > 65535) {
    return std::nullopt;
  }
  return static_cast<std::uint16_t>(value);
}

std::string Uri::name() const {
  return kind + " URI '" + text + "'";
}

std::string Uri::problem(std::string_view what) const {
  return name() + ": " + std::string(what);
}

void Uri::fail(std::string_view what) const {
  throw UriError(problem(what));
}

std::optional<std::string> Uri::string(std::string_view key) const {
  const auto it = query.find(key);
  if (it == query.end()) return std::nullopt;
  return it->second;
}

std::optional<std::int64_t> Uri::integer(std::string_view key) const {
  const auto it = query.find(key);
  if (it == query.end()) return std::nullopt;
  std::int64_t value = 0;
  const std::string& s = it->second;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || ec != std::errc{} || ptr != s.data() + s.size()) {
    fail("option " + it->first + "=" + s + " is not an integer");
  }
  return value;
}

std::optional<double> Uri::number(std::string_view key) const {
  const auto it = query.find(key);
  if (it == query.end()) return std::nullopt;
  const std::string& s = it->second;
  char* end = nullptr;
  const double value = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) {
    fail("option " + it->first + "=" + s + " is not a number");
  }
  return value;
}

}  // namespace zeus::hal
