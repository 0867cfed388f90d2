// Private: constructors behind open_packet_source().
#pragma once

#include <cerrno>
#include <cstring>
#include <memory>
#include <optional>
#include <string_view>

#include "zeus/lidar/packet_source.hpp"

namespace zeus::lidar {

// Each may throw SourceError, io::IoError or hal::UriError; open_packet_source() makes them all
// a SourceError.
std::unique_ptr<PacketSource> open_udp_source(const hal::Uri& uri);
std::unique_ptr<PacketSource> open_pcap_source(const hal::Uri& uri);

}  // namespace zeus::lidar
