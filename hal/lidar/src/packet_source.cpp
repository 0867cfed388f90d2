// The LIDAR sources' URIs in the common grammar, and the dispatch to the two backends.
#include "zeus/lidar/packet_source.hpp"

#include "source_factories.hpp"
#include "zeus/io/byte_stream.hpp"

namespace zeus::lidar {
namespace {

constexpr hal::UriScheme kSchemes[] = {
    {"udp", "udp:HOST:PORT"},
    {"pcap", "pcap:FILE"},
};

}  // namespace

hal::Uri parse_source_uri(std::string_view text) {
  try {
    return hal::parse_uri(text, {"LIDAR source", kSchemes});
  } catch (const hal::UriError& e) {
    throw SourceError(e.what());
  }
}

std::unique_ptr<PacketSource> open_packet_source(std::string_view text) {
  const hal::Uri uri = parse_source_uri(text);
  try {
    if (uri.scheme == "udp") return open_udp_source(uri);
    return open_pcap_source(uri);
  } catch (const hal::UriError& e) {  // an option of the wrong type
    throw SourceError(e.what());
  } catch (const io::IoError& e) {  // a bad address, a socket that will not bind
    throw SourceError(e.what());
  }
}

}  // namespace zeus::lidar
