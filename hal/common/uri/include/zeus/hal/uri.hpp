// The one URI grammar every zeus backend is picked by: `scheme:rest`, where the rest of a scheme
// that takes options ends in `?key=value&key=value`. Each consumer (CAN bus, byte-stream
// transport, LIDAR source, camera) names its schemes once in a table; the grammar checks the
// scheme against it and every error has one shape naming the URI and the bad part:
//   bus URI 'can:vcan0': unknown scheme 'can'; expected socketcan:<interface> or vbus:<name>
//   transport URI 'tcp:h:1?backoff_ms=abc': option backoff_ms=abc is not an integer
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "zeus/hal/config_error.hpp"

namespace zeus::hal {

// A URI that does not follow the grammar or a consumer's options. Consumers rethrow it as their
// own error type at their entry point, so callers catch one type per device.
class UriError : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

struct UriScheme {
  std::string_view name;  // "vbus"
  std::string_view form;  // "vbus:<name>", listed in errors as what is accepted
  // False when the rest is opaque and handed on whole (a GStreamer pipeline, an HTTP URL, an
  // interface name): a '?' in it is not an option separator.
  bool options = true;
};

// What a consumer accepts: `kind` names it in errors ("bus", "camera"), `schemes` lists them.
struct UriGrammar {
  std::string_view kind;
  std::span<const UriScheme> schemes;
};

struct Uri {
  std::string kind;    // the consumer, from the grammar
  std::string text;    // as given
  std::string scheme;  // before the first ':'
  std::string rest;    // after ':' and before the options' '?'
  std::map<std::string, std::string, std::less<>> query;

  // An option's value; throws UriError naming `key=value` when it is not of the type.
  std::optional<std::string> string(std::string_view key) const;
  std::optional<std::int64_t> integer(std::string_view key) const;
  std::optional<double> number(std::string_view key) const;

  // "<kind> URI '<text>'", what every error about this URI starts with.
  std::string name() const;
  // "<name>: <what>": the message of every error about this URI, also a consumer's own (a bad
  // option value, a file that does not exist).
  std::string problem(std::string_view what) const;
  [[noreturn]] void fail(std::string_view what) const;  // throws UriError(problem(what))
};

// Splits `text` by the grammar. Throws UriError on a missing or unknown scheme, on an option
// that is not key=value (an empty one included: `x?`, `x?a=1&&b=2`) and on one given twice.
Uri parse_uri(std::string_view text, const UriGrammar& grammar);

// The network address a rest or an http:// URL carries, `HOST[:PORT]`, split at the last ':'.
struct Authority {
  std::string host;                 // empty = any address (":2368")
  std::optional<std::string> port;  // the text after the last ':'; none without a ':'
};
Authority split_authority(std::string_view text);
// A port number 0..65535 written in decimal, or none when `text` is not one.
std::optional<std::uint16_t> parse_port(std::string_view text);

}  // namespace zeus::hal
