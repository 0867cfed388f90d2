// The small URI grammar every zeus transport uses: `scheme:rest?key=value&key=value`.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace zeus::io {

struct Uri {
  std::string text;    // as given, for error messages
  std::string scheme;  // before the first ':'
  std::string rest;    // between ':' and '?'
  std::map<std::string, std::string, std::less<>> query;

  // Throws IoError("<uri>: option <key>=<value> is not ...") on a bad value.
  std::optional<std::int64_t> integer(std::string_view key) const;
  std::optional<std::string> string(std::string_view key) const;
};

// Throws IoError naming the text on a missing scheme or a malformed query.
Uri parse_uri(std::string_view text);

struct HostPort {
  std::string host;  // empty = any address
  std::uint16_t port = 0;
};
// "HOST:PORT" or ":PORT"; throws IoError naming `uri` on a bad port.
HostPort parse_host_port(std::string_view text, std::string_view uri);

}  // namespace zeus::io
