// The pcap source on captures written here with libpcap: every link type a Velodyne capture
// comes in (Ethernet, Linux cooked SLL and SLL2, loopback, raw IPv4), and damaged files
// (truncated, a corrupt record header, empty, not a capture). A capture is read once: damage
// ends the replay where it is and is reported, and the driver finishes instead of reopening.
#include <gtest/gtest.h>
#include <pcap/pcap.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "zeus/lidar/lidar_driver.hpp"
#include "zeus/lidar/packet_source.hpp"
#include "zeus/sim_lidar/velodyne_simulator.hpp"

namespace zeus::lidar {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

constexpr std::int64_t kStart = 1797156000LL * 1'000'000'000;

class TempDir {
 public:
  TempDir()
      : path_(fs::temp_directory_path() /
              ("zeus_pcap_replay_" + std::to_string(::getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

// The link-layer header a capture of type `link` puts before an IPv4 packet.
std::vector<std::uint8_t> link_header(int link) {
  switch (link) {
    case DLT_EN10MB: {
      std::vector<std::uint8_t> h(14, 0x11);
      h[12] = 0x08;
      h[13] = 0x00;
      return h;
    }
    case DLT_LINUX_SLL: {
      std::vector<std::uint8_t> h(16, 0);
      h[14] = 0x08;
      return h;
    }
    case DLT_LINUX_SLL2: {
      std::vector<std::uint8_t> h(20, 0);
      h[0] = 0x08;  // protocol type first, then reserved, ifindex, ARPHRD, type, address
      h[9] = 6;     // address length
      return h;
    }
    case DLT_NULL: {
      const std::uint32_t family = 2;  // AF_INET in the capturing host's order
      std::vector<std::uint8_t> h(4);
      std::memcpy(h.data(), &family, 4);
      return h;
    }
    default:
      return {};
  }
}

std::vector<std::uint8_t> udp_frame(int link, std::span<const std::uint8_t> payload,
                                    std::uint16_t port) {
  std::vector<std::uint8_t> frame = link_header(link);
  const std::size_t udp_length = 8 + payload.size();
  const std::size_t ip_length = 20 + udp_length;
  const std::uint8_t ip[20] = {0x45,
                               0,
                               static_cast<std::uint8_t>(ip_length >> 8),
                               static_cast<std::uint8_t>(ip_length),
                               0,
                               0,
                               0x40,
                               0,
                               64,
                               17,
                               0,
                               0,
                               192,
                               168,
                               1,
                               201,
                               255,
                               255,
                               255,
                               255};
  frame.insert(frame.end(), ip, ip + 20);
  const std::uint8_t udp[8] = {0x09,
                               0x40,
                               static_cast<std::uint8_t>(port >> 8),
                               static_cast<std::uint8_t>(port),
                               static_cast<std::uint8_t>(udp_length >> 8),
                               static_cast<std::uint8_t>(udp_length),
                               0,
                               0};
  frame.insert(frame.end(), udp, udp + 8);
  frame.insert(frame.end(), payload.begin(), payload.end());
  return frame;
}

// Writes `packets` simulated VLP-16 data packets (600 rpm) as a capture of link type `link`.
void write_capture(const fs::path& path, int link, int packets) {
  sim_lidar::SimulatorConfig config;
  config.calibration = builtin_calibration(Model::kVlp16);
  config.start_utc_ns = kStart;
  sim_lidar::VelodyneSimulator sim(config);
  pcap_t* dead = pcap_open_dead(link, 65535);
  ASSERT_NE(dead, nullptr);
  pcap_dumper_t* dumper = pcap_dump_open(dead, path.c_str());
  ASSERT_NE(dumper, nullptr) << pcap_geterr(dead);
  const double period_ns = 1e9 / sim.packets_per_second();
  std::array<std::uint8_t, kDataPacketBytes> payload{};
  for (int n = 0; n < packets; ++n) {
    const auto stamp = kStart + static_cast<std::int64_t>(n * period_ns);
    sim.data_packet(stamp, payload);
    const std::vector<std::uint8_t> frame = udp_frame(link, payload, 2368);
    pcap_pkthdr header{};
    header.ts.tv_sec = static_cast<time_t>(stamp / 1'000'000'000);
    header.ts.tv_usec = static_cast<suseconds_t>((stamp % 1'000'000'000) / 1000);
    header.caplen = header.len = static_cast<bpf_u_int32>(frame.size());
    pcap_dump(reinterpret_cast<u_char*>(dumper), &header, frame.data());
  }
  pcap_dump_close(dumper);
  pcap_close(dead);
}

// The file's bytes, for damaging a copy.
std::vector<char> bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
void write_bytes(const fs::path& path, const std::vector<char>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

struct Drained {
  int packets = 0;
  std::string damage;
};
Drained drain(const std::string& uri) {
  Drained out;
  auto source = open_packet_source(uri);
  SourcePacket packet;
  for (int polls = 0; polls < 100000 && !source->finished(); ++polls)
    if (source->next(packet, 100)) ++out.packets;
  EXPECT_TRUE(source->finished()) << uri;
  out.damage = source->damage();
  return out;
}

constexpr int kPackets = 400;  // a little over 5 revolutions at 754 packets/s and 10 Hz
constexpr std::size_t kRecordBytes = 16 + 14 + 28 + kDataPacketBytes;  // Ethernet records
constexpr std::size_t kFileHeaderBytes = 24;

TEST(LidarPcapReplay, EveryLinkTypeOfAVelodyneCaptureIsRead) {
  TempDir dir;
  for (const int link : {DLT_EN10MB, DLT_LINUX_SLL, DLT_LINUX_SLL2, DLT_NULL, DLT_RAW, DLT_IPV4}) {
    SCOPED_TRACE(pcap_datalink_val_to_name(link));
    const fs::path file = dir / (std::to_string(link) + ".pcap");
    write_capture(file, link, kPackets);
    const Drained read = drain("pcap:" + file.string());
    EXPECT_EQ(read.packets, kPackets);
    EXPECT_EQ(read.damage, "");
  }
}

TEST(LidarPcapReplay, TruncatedCaptureDeliversWhatIsWholeAndEndsWithItsDamage) {
  TempDir dir;
  const fs::path whole = dir / "whole.pcap", cut = dir / "cut.pcap";
  write_capture(whole, DLT_EN10MB, kPackets);
  std::vector<char> bytes = bytes_of(whole);
  ASSERT_EQ(bytes.size(), kFileHeaderBytes + kPackets * kRecordBytes);
  bytes.resize(bytes.size() - 300);  // the last record loses its tail, as a killed tcpdump's
  write_bytes(cut, bytes);
  for (const std::string options : {"", "?loop=1"}) {
    SCOPED_TRACE(options);
    const Drained read = drain("pcap:" + cut.string() + options);
    EXPECT_EQ(read.packets, kPackets - 1);  // loop=1 does not replay a damaged file
    EXPECT_NE(read.damage.find(cut.string()), std::string::npos) << read.damage;
    EXPECT_NE(read.damage.find("record 400"), std::string::npos) << read.damage;
    EXPECT_NE(read.damage.find("truncated"), std::string::npos) << read.damage;
  }
}

TEST(LidarPcapReplay, CorruptRecordHeaderEndsTheReplayThere) {
  TempDir dir;
  const fs::path whole = dir / "whole.pcap", bad = dir / "bad.pcap";
  write_capture(whole, DLT_EN10MB, kPackets);
  std::vector<char> bytes = bytes_of(whole);
  // Record 51's captured length (bytes 8..11 of its header) claims far more than the snaplen.
  const std::size_t header = kFileHeaderBytes + 50 * kRecordBytes;
  const std::uint32_t huge = 0x7FFFFFF0;
  std::memcpy(bytes.data() + header + 8, &huge, 4);
  write_bytes(bad, bytes);
  const Drained read = drain("pcap:" + bad.string());
  EXPECT_EQ(read.packets, 50);
  EXPECT_NE(read.damage.find("record 51 (after 50 readable records)"), std::string::npos)
      << read.damage;
}

TEST(LidarPcapReplay, EmptyOrForeignFilesAreReplayErrorsNamingTheFile) {
  TempDir dir;
  const fs::path empty = dir / "empty.pcap", text = dir / "notes.pcap";
  write_bytes(empty, {});
  const std::string words = "this is a text file, not a capture\n";
  write_bytes(text, {words.begin(), words.end()});
  for (const fs::path& file : {empty, text, dir / "missing.pcap"}) {
    SCOPED_TRACE(file);
    try {
      open_packet_source("pcap:" + file.string());
      ADD_FAILURE() << "opened";
    } catch (const ReplayError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
  }
}

bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return done();
}

LidarDriverConfig replay_config(const fs::path& file, const std::string& options = "") {
  LidarDriverConfig config;
  config.source = "pcap:" + file.string() + options;
  config.queue_depth = 64;
  config.reopen_backoff_ms = 20;  // a reopen loop would show at once
  return config;
}

TEST(LidarPcapReplay, DriverReadsADamagedCaptureOnceAndFinishes) {
  TempDir dir;
  const fs::path whole = dir / "whole.pcap", cut = dir / "cut.pcap";
  write_capture(whole, DLT_EN10MB, kPackets);
  std::vector<char> bytes = bytes_of(whole);
  bytes.resize(bytes.size() - 300);
  write_bytes(cut, bytes);

  LidarDriver driver(replay_config(cut, "?loop=1"));
  driver.start();
  ASSERT_TRUE(wait_until([&] { return driver.finished(); }, 10s)) << driver.health().detail;
  std::this_thread::sleep_for(200ms);  // long enough for several reopens, were there any
  std::vector<CloudPtr> clouds;
  while (CloudPtr cloud = driver.pop()) clouds.push_back(cloud);
  // 399 packets from azimuth 0: five whole turns of 75.4 packets, then the flushed tail.
  ASSERT_EQ(clouds.size(), 6u);
  for (std::size_t i = 1; i < clouds.size(); ++i)
    EXPECT_GT(clouds[i]->stamp_ns, clouds[i - 1]->stamp_ns) << "time must never go backwards";
  const hal::DriverHealth health = driver.health();
  EXPECT_EQ(health.errors, 1u) << health.detail;
  EXPECT_NE(health.detail.find("truncated"), std::string::npos) << health.detail;
  driver.stop();
}

TEST(LidarPcapReplay, DriverOnAnUnreadableCaptureReportsItOnceAndFinishes) {
  TempDir dir;
  const fs::path empty = dir / "empty.pcap";
  write_bytes(empty, {});
  LidarDriver driver(replay_config(empty));
  driver.start();
  ASSERT_TRUE(wait_until([&] { return driver.finished(); }, 5s)) << driver.health().detail;
  std::this_thread::sleep_for(200ms);
  const hal::DriverHealth health = driver.health();
  EXPECT_EQ(health.errors, 1u) << health.detail;
  EXPECT_NE(health.detail.find(empty.string()), std::string::npos) << health.detail;
  EXPECT_EQ(driver.pop(), nullptr);
  driver.stop();
}

}  // namespace
}  // namespace zeus::lidar
