// Replay of a capture (libpcap offline reader): Ethernet, Linux cooked (SLL and SLL2, what
// `tcpdump -i any` writes), BSD loopback and raw IPv4 frames, UDP to the data or position port;
// anything else in the file is skipped. Pacing follows the capture timestamps (real time or
// scaled) or runs as fast as the reader consumes. A file is read once: damage (a truncated
// last record, a corrupt record header) ends the replay there and is reported, never retried.
#include <pcap/pcap.h>

#include <chrono>
#include <optional>
#include <thread>

#include "source_factories.hpp"

namespace zeus::lidar {
namespace {

constexpr int kLinkEthernet = DLT_EN10MB, kLinkLinuxSll = DLT_LINUX_SLL,
              kLinkLinuxSll2 = DLT_LINUX_SLL2, kLinkRaw = DLT_RAW, kLinkIpv4 = DLT_IPV4,
              kLinkNull = DLT_NULL;
constexpr std::uint16_t kEtherTypeIpv4 = 0x0800, kEtherTypeVlan = 0x8100;

std::uint16_t be16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

// Offset of the IPv4 header inside a frame of link type `link`, or nullopt when the frame
// carries something else (ARP, IPv6, a runt).
std::optional<std::size_t> ipv4_offset(int link, const std::uint8_t* frame, std::size_t length) {
  switch (link) {
    case kLinkEthernet: {
      if (length < 14) return std::nullopt;
      std::uint16_t ethertype = be16(frame + 12);
      std::size_t offset = 14;
      if (ethertype == kEtherTypeVlan && length >= 18) {  // one VLAN tag
        ethertype = be16(frame + 16);
        offset = 18;
      }
      if (ethertype != kEtherTypeIpv4) return std::nullopt;
      return offset;
    }
    case kLinkLinuxSll:  // 16-byte header, protocol in its last two bytes
      if (length < 16 || be16(frame + 14) != kEtherTypeIpv4) return std::nullopt;
      return 16;
    case kLinkLinuxSll2:  // 20-byte header, protocol in its first two bytes
      if (length < 20 || be16(frame) != kEtherTypeIpv4) return std::nullopt;
      return 20;
    case kLinkNull:  // 4-byte address family in the capturing host's byte order
      return 4;
    default:  // raw IP
      return 0;
  }
}

bool supported_link(int link) {
  return link == kLinkEthernet || link == kLinkLinuxSll || link == kLinkLinuxSll2 ||
         link == kLinkRaw || link == kLinkIpv4 || link == kLinkNull;
}

class PcapPacketSource final : public PacketSource {
 public:
  PcapPacketSource(std::string uri, std::string path, double rate, std::uint16_t data_port,
                   std::uint16_t position_port, bool loop)
      : uri_(std::move(uri)),
        path_(std::move(path)),
        rate_(rate),
        data_port_(data_port),
        position_port_(position_port),
        loop_(loop) {
    open();
  }
  ~PcapPacketSource() override {
    if (pcap_) pcap_close(pcap_);
  }

  bool next(SourcePacket& out, int timeout_ms) override {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (!finished_) {
      if (!pending_ && !read_frame()) continue;
      if (rate_ > 0) {
        // Real-time pacing: the capture's time since its first packet, divided by rate.
        const auto due =
            start_wall_ + std::chrono::nanoseconds(static_cast<std::int64_t>(
                              static_cast<double>(pending_stamp_ns_ - first_stamp_ns_) / rate_));
        if (due > std::chrono::steady_clock::now()) {
          if (due > deadline) {
            std::this_thread::sleep_until(deadline);
            return false;
          }
          std::this_thread::sleep_until(due);
        }
      }
      out = std::move(pending_packet_);
      pending_ = false;
      return true;
    }
    return false;
  }

  bool finished() const override { return finished_; }
  std::string damage() const override { return damage_; }
  std::string describe() const override { return uri_; }

 private:
  void open() {
    char error[PCAP_ERRBUF_SIZE] = {0};
    pcap_ = pcap_open_offline(path_.c_str(), error);
    if (!pcap_) throw ReplayError(uri_ + ": " + error);
    link_ = pcap_datalink(pcap_);
    if (!supported_link(link_)) {
      const char* name = pcap_datalink_val_to_name(link_);
      pcap_close(pcap_);
      pcap_ = nullptr;
      throw ReplayError(uri_ + ": unsupported link type " + std::to_string(link_) + " (" +
                        (name ? name : "unknown") +
                        "; expected Ethernet, Linux cooked SLL/SLL2, loopback or raw IPv4)");
    }
  }

  // Reads one frame; true if it was a Velodyne UDP packet (now pending).
  bool read_frame() {
    pcap_pkthdr* header = nullptr;
    const std::uint8_t* frame = nullptr;
    const int status = pcap_next_ex(pcap_, &header, &frame);
    if (status == PCAP_ERROR_BREAK) {  // end of file
      if (loop_ && records_ > 0) {
        pcap_close(pcap_);
        pcap_ = nullptr;
        open();
        loop_offset_ns_ = last_stamp_ns_ - first_stamp_ns_ + 100'000'000;
        first_file_stamp_ns_.reset();
        records_ = 0;
        return false;
      }
      finished_ = true;
      return false;
    }
    if (status != 1) {
      // A truncated last record or a corrupt record header: the rest of the file cannot be
      // framed. What came before was delivered; the replay ends here, once.
      damage_ = uri_ + ": record " + std::to_string(records_ + 1) + " (after " +
                std::to_string(records_) + " readable records): " + pcap_geterr(pcap_);
      finished_ = true;
      return false;
    }
    ++records_;
    ++frames_;
    const std::int64_t file_stamp_ns =
        static_cast<std::int64_t>(header->ts.tv_sec) * 1'000'000'000 +
        static_cast<std::int64_t>(header->ts.tv_usec) * 1000;
    if (!first_file_stamp_ns_) first_file_stamp_ns_ = file_stamp_ns;
    const std::int64_t stamp_ns = file_stamp_ns + loop_offset_ns_;
    if (frames_ == 1) {
      first_stamp_ns_ = stamp_ns;
      start_wall_ = std::chrono::steady_clock::now();
    }
    last_stamp_ns_ = stamp_ns;
    const std::size_t length = header->caplen;
    const std::optional<std::size_t> ip = ipv4_offset(link_, frame, length);
    if (!ip) return false;
    const std::size_t offset = *ip;
    if (length < offset + 20 || (frame[offset] >> 4) != 4) return false;
    const std::size_t ip_header = static_cast<std::size_t>(frame[offset] & 0x0F) * 4;
    const bool fragment = ((frame[offset + 6] & 0x3F) | frame[offset + 7]) != 0;
    if (frame[offset + 9] != 17 || fragment || ip_header < 20) return false;
    const std::size_t udp = offset + ip_header;
    if (length < udp + 8) return false;
    const auto port = static_cast<std::uint16_t>((frame[udp + 2] << 8) | frame[udp + 3]);
    const std::size_t udp_length = static_cast<std::size_t>((frame[udp + 4] << 8) | frame[udp + 5]);
    if (port != data_port_ && port != position_port_) return false;
    // Payload as the UDP header says, limited to what was captured (a short one gets rejected).
    std::size_t payload = udp_length >= 8 ? udp_length - 8 : 0;
    payload = std::min(payload, length - udp - 8);
    pending_packet_.port = port == data_port_ ? PacketPort::kData : PacketPort::kPosition;
    pending_packet_.payload.assign(frame + udp + 8, frame + udp + 8 + payload);
    pending_packet_.receive_utc_ns = stamp_ns;
    pending_stamp_ns_ = stamp_ns;
    pending_ = true;
    return true;
  }

  std::string uri_, path_;
  double rate_;  // 0 = as fast as read, 1 = real time
  std::uint16_t data_port_, position_port_;
  bool loop_;
  pcap_t* pcap_ = nullptr;
  int link_ = 0;
  bool finished_ = false;
  std::string damage_;
  std::uint64_t records_ = 0;  // of the current pass through the file
  bool pending_ = false;
  SourcePacket pending_packet_;
  std::int64_t pending_stamp_ns_ = 0, first_stamp_ns_ = 0, last_stamp_ns_ = 0;
  std::int64_t loop_offset_ns_ = 0;
  std::optional<std::int64_t> first_file_stamp_ns_;
  std::uint64_t frames_ = 0;
  std::chrono::steady_clock::time_point start_wall_;
};

}  // namespace

std::unique_ptr<PacketSource> open_pcap_source(const hal::Uri& uri) {
  if (uri.rest.empty()) throw SourceError(uri.problem("missing file path"));
  double rate = 0.0;
  const std::string rate_text = uri.string("rate").value_or("fast");
  if (rate_text == "realtime") {
    rate = 1.0;
  } else if (rate_text != "fast") {
    char* end = nullptr;
    rate = std::strtod(rate_text.c_str(), &end);
    if (end == rate_text.c_str() || *end != '\0' || !(rate > 0.0) || rate > 1000.0)
      throw SourceError(uri.problem("option rate=" + rate_text +
                                    " is not realtime, fast or a factor in (0, 1000]"));
  }
  const auto port = [&](const char* key, std::int64_t fallback) {
    const std::int64_t value = uri.integer(key).value_or(fallback);
    if (value <= 0 || value > 65535)
      throw SourceError(uri.problem(std::string("option ") + key + "=" + std::to_string(value) +
                                    " is not a port"));
    return static_cast<std::uint16_t>(value);
  };
  const bool loop = uri.integer("loop").value_or(0) != 0;
  return std::make_unique<PcapPacketSource>(uri.text, uri.rest, rate, port("data_port", 2368),
                                            port("position_port", 8308), loop);
}

}  // namespace zeus::lidar
