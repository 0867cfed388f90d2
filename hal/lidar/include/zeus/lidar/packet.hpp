// Velodyne UDP payloads, defined once: decoders and encoders side by side.
// Data packet (port 2368, 1206 bytes): 12 blocks of [flag u16][azimuth u16 0.01 deg][32 x
// (distance u16, intensity u8)], then timestamp u32 (us past the hour) and two factory bytes
// (return mode, product id; HDL-64E sends a rotating status type/value pair instead).
// Position packet (port 8308, 512 bytes): timestamp u32 at 198, PPS status at 202, NMEA
// $GPRMC sentence from 206. All multi-byte fields little-endian.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace zeus::lidar {

inline constexpr std::size_t kDataPacketBytes = 1206;
inline constexpr std::size_t kPositionPacketBytes = 512;
inline constexpr int kBlocksPerPacket = 12;
inline constexpr int kReturnsPerBlock = 32;
inline constexpr std::uint16_t kUpperBlockFlag = 0xEEFF;  // lasers 0-31 (every model)
inline constexpr std::uint16_t kLowerBlockFlag = 0xDDFF;  // HDL-64E lasers 32-63
inline constexpr std::uint16_t kAzimuthCount = 36000;     // 0.01 degree units per turn
inline constexpr std::uint32_t kMicrosecondsPerHour = 3'600'000'000u;

// Product ids in factory byte 1205.
enum class ProductId : std::uint8_t {
  kHdl32e = 0x21,
  kVlp16 = 0x22,
  kPuckLite = 0x23,
  kPuckHiRes = 0x24,
  kVlp32c = 0x28,
};

struct RawReturn {
  std::uint16_t distance = 0;  // counts of the calibration's distance_resolution; 0 = no return
  std::uint8_t intensity = 0;
};

struct RawBlock {
  std::uint16_t flag = kUpperBlockFlag;
  std::uint16_t azimuth = 0;  // 0.01 degree, 0..35999
  std::array<RawReturn, kReturnsPerBlock> returns{};
};

struct DataPacket {
  std::array<RawBlock, kBlocksPerPacket> blocks{};
  std::uint32_t timestamp_us = 0;  // microseconds past the hour, time of the first firing
  std::uint8_t factory_return = 0;
  std::uint8_t factory_product = 0;
};

enum class PacketErrorKind : std::uint8_t {
  kShort,
  kLong,
  kBadBlockFlag,
  kBadAzimuth,
  kBadTimestamp
};

// Why a packet was rejected: what, where (byte offset) and the offending value.
struct PacketError {
  PacketErrorKind kind;
  std::size_t offset = 0;
  std::uint32_t value = 0;
  std::string describe() const;
};

// Checks size, block flags, azimuths (< 36000) and timestamp (< 1 hour).
std::optional<PacketError> decode_data_packet(std::span<const std::uint8_t> bytes, DataPacket& out);
void encode_data_packet(const DataPacket& packet, std::span<std::uint8_t, kDataPacketBytes> out);

enum class PpsStatus : std::uint8_t { kAbsent = 0, kSynchronizing = 1, kLocked = 2, kError = 3 };

struct PositionPacket {
  std::uint32_t timestamp_us = 0;
  PpsStatus pps = PpsStatus::kAbsent;
  std::string nmea;  // without trailing CR LF / NULs; empty when the GNSS sends nothing
};

std::optional<PacketError> decode_position_packet(std::span<const std::uint8_t> bytes,
                                                  PositionPacket& out);
void encode_position_packet(const PositionPacket& packet,
                            std::span<std::uint8_t, kPositionPacketBytes> out);

// UTC carried by a $GPRMC/$GNRMC sentence: seconds since the Unix epoch.
struct RmcTime {
  std::int64_t utc_ns = 0;
  bool valid = false;  // status 'A'
};
// Parses time and date of an RMC sentence, verifying its checksum; nullopt if not an RMC or
// malformed. `error` (when given) says why.
std::optional<RmcTime> parse_rmc_time(std::string_view sentence, std::string* error = nullptr);
// Builds a checksummed $GPRMC sentence (no CR LF: the position packet encoder adds it).
std::string format_rmc(std::int64_t utc_ns, double lat_deg, double lon_deg, double speed_mps,
                       double course_deg);

}  // namespace zeus::lidar
