#include "zeus/io/uri.hpp"

#include <charconv>

#include "zeus/io/byte_stream.hpp"

namespace zeus::io {

Uri parse_uri(std::string_view text) {
  Uri uri;
  uri.text = std::string(text);
  const auto colon = text.find(':');
  if (colon == std::string_view::npos || colon == 0) {
    throw IoError("'" + uri.text + "': expected scheme:address (e.g. tcp:127.0.0.1:3001)");
  }
  uri.scheme = std::string(text.substr(0, colon));
  auto rest = text.substr(colon + 1);
  const auto question = rest.find('?');
  uri.rest = std::string(rest.substr(0, question));
  if (question == std::string_view::npos) return uri;
  auto query = rest.substr(question + 1);
  while (!query.empty()) {
    const auto amp = query.find('&');
    const auto item = query.substr(0, amp);
    const auto eq = item.find('=');
    if (eq == std::string_view::npos || eq == 0) {
      throw IoError("'" + uri.text + "': option '" + std::string(item) + "' is not key=value");
    }
    uri.query.emplace(std::string(item.substr(0, eq)), std::string(item.substr(eq + 1)));
    if (amp == std::string_view::npos) break;
    query = query.substr(amp + 1);
  }
  return uri;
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
  const auto& s = it->second;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc{} || ptr != s.data() + s.size()) {
    throw IoError("'" + text + "': option " + it->first + "=" + s + " is not an integer");
  }
  return value;
}

HostPort parse_host_port(std::string_view text, std::string_view uri) {
  const auto colon = text.rfind(':');
  if (colon == std::string_view::npos) {
    throw IoError("'" + std::string(uri) + "': expected HOST:PORT, got '" + std::string(text) +
                  "'");
  }
  HostPort hp;
  hp.host = std::string(text.substr(0, colon));
  const auto port_text = text.substr(colon + 1);
  unsigned value = 0;
  const auto [ptr, ec] =
      std::from_chars(port_text.data(), port_text.data() + port_text.size(), value);
  if (port_text.empty() || ec != std::errc{} || ptr != port_text.data() + port_text.size() ||
      value > 65535) {
    throw IoError("'" + std::string(uri) + "': port '" + std::string(port_text) +
                  "' is not 0..65535");
  }
  hp.port = static_cast<std::uint16_t>(value);
  return hp;
}

}  // namespace zeus::io
