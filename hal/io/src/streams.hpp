// Concrete transports behind open_stream(); private to zeus_hal_io.
#pragma once

#include <memory>

#include "zeus/io/byte_stream.hpp"
#include "zeus/io/uri.hpp"

namespace zeus::io::detail {

std::unique_ptr<ByteStream> open_serial(const hal::Uri& uri);
std::unique_ptr<ByteStream> open_tcp_client(const hal::Uri& uri);
std::unique_ptr<ByteStream> open_tcp_listen(const hal::Uri& uri);
std::unique_ptr<ByteStream> open_udp(const hal::Uri& uri);
std::unique_ptr<ByteStream> open_file(const hal::Uri& uri);
std::unique_ptr<ByteStream> open_pty(const hal::Uri& uri);

}  // namespace zeus::io::detail
