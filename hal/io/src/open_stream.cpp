#include <poll.h>

#include "streams.hpp"

namespace zeus::io {

bool ByteStream::wait_readable(int timeout_ms) const {
  pollfd p{fd(), POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN);
}

std::unique_ptr<ByteStream> open_stream(std::string_view text) {
  const hal::Uri uri = parse_transport_uri(text);  // the scheme is one of the six below
  try {
    if (uri.scheme == "serial") return detail::open_serial(uri);
    if (uri.scheme == "tcp") return detail::open_tcp_client(uri);
    if (uri.scheme == "tcp-listen") return detail::open_tcp_listen(uri);
    if (uri.scheme == "udp") return detail::open_udp(uri);
    if (uri.scheme == "file") return detail::open_file(uri);
    return detail::open_pty(uri);
  } catch (const hal::UriError& e) {  // an option of the wrong type
    throw IoError(e.what());
  }
}

}  // namespace zeus::io
