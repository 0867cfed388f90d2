#include "zeus/io/uri.hpp"

#include <utility>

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
  hal::Authority authority = hal::split_authority(text);
  if (!authority.port) {
    throw IoError(std::string(where) + ": expected HOST:PORT, got '" + std::string(text) + "'");
  }
  const auto port = hal::parse_port(*authority.port);
  if (!port) {
    throw IoError(std::string(where) + ": port '" + *authority.port + "' is not 0..65535");
  }
  return {std::move(authority.host), *port};
}

}  // namespace zeus::io
