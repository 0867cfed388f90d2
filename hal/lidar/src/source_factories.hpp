// Private: constructors behind open_packet_source().
#pragma once

#include <cerrno>
#include <cstring>
#include <memory>
#include <optional>
#include <string_view>

#include "zeus/lidar/packet_source.hpp"

namespace zeus::lidar {

std::unique_ptr<PacketSource> open_udp_source(std::string_view uri);
std::unique_ptr<PacketSource> open_pcap_source(std::string_view uri);

}  // namespace zeus::lidar
