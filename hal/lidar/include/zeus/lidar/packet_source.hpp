// Where Velodyne payloads come from, picked by a URI:
//   udp:HOST:PORT[?position=PORT&rcvbuf=BYTES]   live sensor (default data 2368, position 8308)
//   pcap:PATH[?rate=realtime|fast|<factor>&data_port=2368&position_port=8308&loop=1]
// Every source is non-blocking beyond the timeout it is given, so a driver thread can always
// notice a stop request or a dead sensor.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "zeus/hal/config_error.hpp"
#include "zeus/hal/uri.hpp"

namespace zeus::lidar {

class SourceError : public hal::ConfigError {
 public:
  using hal::ConfigError::ConfigError;
};

// A replay that can never be read (missing, empty, not a capture, unsupported link type):
// opening it again would fail the same way, so a driver ends instead of retrying.
class ReplayError : public SourceError {
 public:
  using SourceError::SourceError;
};

enum class PacketPort : std::uint8_t { kData, kPosition };

struct SourcePacket {
  PacketPort port = PacketPort::kData;
  std::vector<std::uint8_t> payload;  // UDP payload (capacity reused between calls)
  std::int64_t receive_utc_ns = 0;    // kernel receive time, or capture time for pcap
};

class PacketSource {
 public:
  virtual ~PacketSource() = default;
  // Waits up to timeout_ms; true if `out` holds a packet. Throws SourceError on failures of a
  // live source (socket error) — the driver reopens it. A damaged replay is not a failure: it
  // ends there, and damage() says why.
  virtual bool next(SourcePacket& out, int timeout_ms) = 0;
  // A replay that reached its end, or the damage that ended it (never true for live sources).
  virtual bool finished() const { return false; }
  // Why a replay ended before its end ("pcap:x.pcap: record 812: truncated dump file ..."),
  // empty if it was read whole.
  virtual std::string damage() const { return {}; }
  virtual std::string describe() const = 0;
};

// Checks the scheme and splits the options; throws SourceError ("LIDAR source URI '<text>': ...").
hal::Uri parse_source_uri(std::string_view text);
// Throws SourceError naming the URI and the bad part; ReplayError for a capture that cannot be
// read at all.
std::unique_ptr<PacketSource> open_packet_source(std::string_view uri);

}  // namespace zeus::lidar
