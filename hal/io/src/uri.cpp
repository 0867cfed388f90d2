#include "zeus/io/uri.hpp"

#include <charconv>

#include "zeus/io/byte_stream.hpp"

namespace zeus::io {

namespace {

constexpr hal::UriScheme kSchemes[] = {
    {"serial", "serial:PATH?baud=N"},
    {"tcp", "tcp:HOST:PORT"},
    {"tcp-listen", "tcp-listen:HOST:PORT"},
    {"udp", "udp:[HOST]:PORT"},
    {"file", "file:PATH"},
    {"pty", "pty:[LINK]"},
};

}  // namespace

hal::Uri parse_transport_uri(std::string_view text) {
  try {
    return hal::parse_uri(text, {"transport", kSchemes});
  } catch (const hal::UriError& e) {
    throw IoError(e.what());
  }
}

HostPort parse_host_port(std::string_view text, std::string_view where) {
  const auto colon = text.rfind(':');
  if (colon == std::string_view::npos) {
    throw IoError(std::string(where) + ": expected HOST:PORT, got '" + std::string(text) + "'");
  }
  HostPort hp;
  hp.host = std::string(text.substr(0, colon));
  const auto port_text = text.substr(colon + 1);
  unsigned value = 0;
  const auto [ptr, ec] =
      std::from_chars(port_text.data(), port_text.data() + port_text.size(), value);
  if (port_text.empty() || ec != std::errc{} || ptr != port_text.data() + port_text.size() ||
      value > 65535) {
    throw IoError(std::string(where) + ": port '" + std::string(port_text) + "' is not 0..65535");
  }
  hp.port = static_cast<std::uint16_t>(value);
  return hp;
}

}  // namespace zeus::io
