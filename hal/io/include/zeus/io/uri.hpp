// The transports' URIs (the schemes listed in byte_stream.hpp) in the common grammar of
// zeus/hal/uri.hpp, and the HOST:PORT address the network ones carry.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "zeus/hal/uri.hpp"

namespace zeus::io {

// Checks the scheme and splits the options; throws IoError ("transport URI '<text>': ...").
hal::Uri parse_transport_uri(std::string_view text);

struct HostPort {
  std::string host;  // empty = any address
  std::uint16_t port = 0;
};
// "HOST:PORT" or ":PORT"; throws IoError "<where>: <problem>" on a bad one, `where` naming what
// it came from (a Uri's name()).
HostPort parse_host_port(std::string_view text, std::string_view where);

}  // namespace zeus::io
