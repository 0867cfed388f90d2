#include "capture_reader.hpp"

#include <cstdio>

#include "zeus/hal/progress.hpp"
#include "zeus/lidar/packet_source.hpp"

namespace zeus::lidar::tool {
namespace {

// Azimuth advance and sensor time between consecutive data packets, summed over the stream.
class RateMeter {
 public:
  void observe(const DataPacket& packet) {
    const int azimuth = packet.blocks[0].azimuth;
    if (previous_azimuth_ >= 0) {
      int advance = (azimuth - previous_azimuth_) % kAzimuthCount;
      if (advance < 0) advance += kAzimuthCount;
      const std::int64_t dt = wrapped_delta_us(packet.timestamp_us, previous_us_);
      if (advance < kAzimuthCount / 2 && dt > 0 && dt < 100'000) {  // same spin, no long gap
        azimuth_cdeg_ += advance;
        time_us_ += static_cast<double>(dt);
      }
    }
    previous_azimuth_ = azimuth;
    previous_us_ = packet.timestamp_us;
  }
  double rpm() const {
    return time_us_ > 0 ? (azimuth_cdeg_ / kAzimuthCount) / (time_us_ / 60e6) : 0.0;
  }

 private:
  int previous_azimuth_ = -1;
  std::uint32_t previous_us_ = 0;
  double azimuth_cdeg_ = 0, time_us_ = 0;
};

std::string identity_of(const DataPacket& packet) {
  for (const RawBlock& block : packet.blocks)
    if (block.flag == kLowerBlockFlag) return "lower-block flags";
  char text[48];
  std::snprintf(text, sizeof text, "factory byte 1205 = 0x%02X", packet.factory_product);
  return text;
}

// The factory return byte, when it names a mode (HDL-64E packets carry status there).
std::optional<ReturnMode> return_mode_of(const DataPacket& packet) {
  for (const ReturnMode mode : {ReturnMode::kStrongest, ReturnMode::kLast, ReturnMode::kDual})
    if (packet.factory_return == static_cast<std::uint8_t>(mode)) return mode;
  return std::nullopt;
}

// A pcap record of a Velodyne packet: record header, Ethernet, IPv4 and UDP headers.
constexpr std::uintmax_t kRecordOverhead = 16 + 14 + 20 + 8;

}  // namespace

StreamSummary read_stream(const std::string& uri, const ScannerConfig& config,
                          const ReadLimits& limits,
                          const std::function<void(const PointCloud&)>& on_cloud) {
  StreamSummary summary;
  std::uint64_t revolutions = 0;
  LidarScanner scanner(config, [&](PointCloud&& cloud) {
    ++revolutions;
    if (on_cloud) on_cloud(cloud);
  });
  const std::unique_ptr<PacketSource> source = open_packet_source(uri);
  const bool replay = uri.rfind("pcap:", 0) == 0;
  hal::Progress progress(replay ? parse_source_uri(uri).rest : std::string());
  std::uintmax_t consumed = 0;
  RateMeter rate;
  std::optional<std::int64_t> first_ns;
  std::int64_t last_ns = 0;
  std::uint64_t lost_before = 0;
  SourcePacket packet;
  DataPacket decoded;
  const auto done = [&] {
    return (limits.stop && *limits.stop) ||
           (limits.max_revolutions != 0 && revolutions >= limits.max_revolutions);
  };
  while (!source->finished() && !done()) {
    if (!source->next(packet, 200)) continue;
    consumed += packet.payload.size() + kRecordOverhead;
    progress.update(consumed);
    if (!first_ns) first_ns = packet.receive_utc_ns;
    last_ns = packet.receive_utc_ns;
    if (packet.port == PacketPort::kPosition) {
      scanner.on_position_packet(packet.payload, packet.receive_utc_ns);
      continue;
    }
    const bool whole = !decode_data_packet(packet.payload, decoded);
    if (whole) {
      rate.observe(decoded);
      if (summary.identity.empty()) summary.identity = identity_of(decoded);
    }
    scanner.on_data_packet(packet.payload, packet.receive_utc_ns);
    if (scanner.stats().lost_packets != lost_before) ++summary.gaps;
    lost_before = scanner.stats().lost_packets;
    if (whole && !summary.return_mode && scanner.model() && !is_hdl64(*scanner.model()))
      summary.return_mode = return_mode_of(decoded);
  }
  progress.clear();
  if (!done()) scanner.flush();
  summary.model = scanner.model();
  summary.time_source = scanner.time_source();
  summary.stats = scanner.stats();
  summary.rpm = rate.rpm();
  summary.duration_s = first_ns ? static_cast<double>(last_ns - *first_ns) * 1e-9 : 0.0;
  summary.damage = source->damage();
  return summary;
}

}  // namespace zeus::lidar::tool
