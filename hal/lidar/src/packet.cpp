#include "zeus/lidar/packet.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <vector>

namespace zeus::lidar {
namespace {

std::uint16_t read_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t read_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
void write_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void write_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

constexpr std::size_t kBlockBytes = 100;
constexpr std::size_t kTimestampOffset = 1200;
constexpr std::size_t kPositionTimestampOffset = 198;
constexpr std::size_t kPpsOffset = 202;
constexpr std::size_t kNmeaOffset = 206;
constexpr std::size_t kNmeaMaxBytes = kPositionPacketBytes - kNmeaOffset;

}  // namespace

std::string PacketError::describe() const {
  char text[160];
  switch (kind) {
    case PacketErrorKind::kShort:
      std::snprintf(text, sizeof text, "packet too short: %u bytes", value);
      break;
    case PacketErrorKind::kLong:
      std::snprintf(text, sizeof text, "packet too long: %u bytes", value);
      break;
    case PacketErrorKind::kBadBlockFlag:
      std::snprintf(text, sizeof text, "byte %zu: block flag 0x%04X is not 0xEEFF/0xDDFF", offset,
                    value);
      break;
    case PacketErrorKind::kBadAzimuth:
      std::snprintf(text, sizeof text, "byte %zu: azimuth %u >= 36000", offset, value);
      break;
    case PacketErrorKind::kBadTimestamp:
      std::snprintf(text, sizeof text, "byte %zu: timestamp %u us is past one hour", offset, value);
      break;
  }
  return text;
}

std::optional<PacketError> decode_data_packet(std::span<const std::uint8_t> bytes,
                                              DataPacket& out) {
  if (bytes.size() < kDataPacketBytes)
    return PacketError{PacketErrorKind::kShort, 0, static_cast<std::uint32_t>(bytes.size())};
  if (bytes.size() > kDataPacketBytes)
    return PacketError{PacketErrorKind::kLong, 0, static_cast<std::uint32_t>(bytes.size())};
  const std::uint8_t* p = bytes.data();
  for (int b = 0; b < kBlocksPerPacket; ++b) {
    const std::uint8_t* block = p + b * kBlockBytes;
    RawBlock& raw = out.blocks[b];
    raw.flag = read_u16(block);  // bytes FF EE on the wire
    if (raw.flag != kUpperBlockFlag && raw.flag != kLowerBlockFlag)
      return PacketError{PacketErrorKind::kBadBlockFlag, b * kBlockBytes, raw.flag};
    raw.azimuth = read_u16(block + 2);
    if (raw.azimuth >= kAzimuthCount)
      return PacketError{PacketErrorKind::kBadAzimuth, b * kBlockBytes + 2, raw.azimuth};
    const std::uint8_t* r = block + 4;
    for (int i = 0; i < kReturnsPerBlock; ++i, r += 3) {
      raw.returns[i].distance = read_u16(r);
      raw.returns[i].intensity = r[2];
    }
  }
  out.timestamp_us = read_u32(p + kTimestampOffset);
  if (out.timestamp_us >= kMicrosecondsPerHour)
    return PacketError{PacketErrorKind::kBadTimestamp, kTimestampOffset, out.timestamp_us};
  out.factory_return = p[1204];
  out.factory_product = p[1205];
  return std::nullopt;
}

void encode_data_packet(const DataPacket& packet, std::span<std::uint8_t, kDataPacketBytes> out) {
  std::uint8_t* p = out.data();
  for (int b = 0; b < kBlocksPerPacket; ++b) {
    std::uint8_t* block = p + b * kBlockBytes;
    const RawBlock& raw = packet.blocks[b];
    write_u16(block, raw.flag);
    write_u16(block + 2, raw.azimuth);
    std::uint8_t* r = block + 4;
    for (int i = 0; i < kReturnsPerBlock; ++i, r += 3) {
      write_u16(r, raw.returns[i].distance);
      r[2] = raw.returns[i].intensity;
    }
  }
  write_u32(p + kTimestampOffset, packet.timestamp_us);
  p[1204] = packet.factory_return;
  p[1205] = packet.factory_product;
}

std::optional<PacketError> decode_position_packet(std::span<const std::uint8_t> bytes,
                                                  PositionPacket& out) {
  if (bytes.size() < kPositionPacketBytes)
    return PacketError{PacketErrorKind::kShort, 0, static_cast<std::uint32_t>(bytes.size())};
  if (bytes.size() > kPositionPacketBytes)
    return PacketError{PacketErrorKind::kLong, 0, static_cast<std::uint32_t>(bytes.size())};
  out.timestamp_us = read_u32(bytes.data() + kPositionTimestampOffset);
  if (out.timestamp_us >= kMicrosecondsPerHour)
    return PacketError{PacketErrorKind::kBadTimestamp, kPositionTimestampOffset, out.timestamp_us};
  const std::uint8_t pps = bytes[kPpsOffset];
  out.pps = pps <= 3 ? static_cast<PpsStatus>(pps) : PpsStatus::kError;
  std::size_t length = 0;
  while (length < kNmeaMaxBytes && bytes[kNmeaOffset + length] != 0) ++length;
  out.nmea.assign(reinterpret_cast<const char*>(bytes.data() + kNmeaOffset), length);
  while (!out.nmea.empty() && (out.nmea.back() == '\n' || out.nmea.back() == '\r'))
    out.nmea.pop_back();
  return std::nullopt;
}

void encode_position_packet(const PositionPacket& packet,
                            std::span<std::uint8_t, kPositionPacketBytes> out) {
  std::memset(out.data(), 0, out.size());
  write_u32(out.data() + kPositionTimestampOffset, packet.timestamp_us);
  out[kPpsOffset] = static_cast<std::uint8_t>(packet.pps);
  std::string nmea = packet.nmea;
  if (!nmea.empty()) nmea += "\r\n";
  const std::size_t length = std::min(nmea.size(), kNmeaMaxBytes);
  std::memcpy(out.data() + kNmeaOffset, nmea.data(), length);
}

namespace {

bool two_digits(std::string_view text, std::size_t at, int& value) {
  if (at + 2 > text.size()) return false;
  const char a = text[at], b = text[at + 1];
  if (a < '0' || a > '9' || b < '0' || b > '9') return false;
  value = (a - '0') * 10 + (b - '0');
  return true;
}

std::int64_t days_from_civil(int y, int m, int d) {
  using namespace std::chrono;
  return sys_days{year{y} / month{static_cast<unsigned>(m)} / day{static_cast<unsigned>(d)}}
      .time_since_epoch()
      .count();
}

std::optional<RmcTime> rmc_error(std::string* error, std::string message) {
  if (error) *error = std::move(message);
  return std::nullopt;
}

}  // namespace

std::optional<RmcTime> parse_rmc_time(std::string_view sentence, std::string* error) {
  if (sentence.size() < 7 || sentence[0] != '$' || sentence.substr(3, 3) != "RMC")
    return rmc_error(error, "not an RMC sentence");
  const std::size_t star = sentence.rfind('*');
  if (star == std::string_view::npos || star + 3 > sentence.size())
    return rmc_error(error, "RMC without checksum");
  std::uint8_t sum = 0;
  for (std::size_t i = 1; i < star; ++i) sum = static_cast<std::uint8_t>(sum ^ sentence[i]);
  unsigned expected = 0;
  if (std::sscanf(std::string(sentence.substr(star + 1, 2)).c_str(), "%2x", &expected) != 1 ||
      expected != sum)
    return rmc_error(error, "RMC checksum mismatch");
  // Fields: 1 time hhmmss[.ss], 2 status, ..., 9 date ddmmyy.
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  const std::string_view body = sentence.substr(0, star);
  while (true) {
    const std::size_t comma = body.find(',', start);
    fields.push_back(
        body.substr(start, comma == std::string_view::npos ? body.npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (fields.size() < 10) return rmc_error(error, "RMC has fewer than 10 fields");
  int hh, mm, ss, day, month, year;
  const std::string_view time = fields[1], date = fields[9];
  if (!two_digits(time, 0, hh) || !two_digits(time, 2, mm) || !two_digits(time, 4, ss) || hh > 23 ||
      mm > 59 || ss > 60)
    return rmc_error(error, "RMC time field malformed (" + std::string(time) + ")");
  if (date.size() != 6 || !two_digits(date, 0, day) || !two_digits(date, 2, month) ||
      !two_digits(date, 4, year) || day < 1 || day > 31 || month < 1 || month > 12)
    return rmc_error(error, "RMC date field malformed (" + std::string(date) + ")");
  double fraction = 0.0;
  if (time.size() > 6 && time[6] == '.') fraction = std::atof(std::string(time.substr(6)).c_str());
  const std::int64_t days = days_from_civil(2000 + year, month, day);
  RmcTime out;
  out.utc_ns = ((days * 86400 + hh * 3600 + mm * 60 + ss) * 1'000'000'000LL) +
               static_cast<std::int64_t>(std::llround(fraction * 1e9));
  out.valid = fields[2] == "A";
  return out;
}

std::string format_rmc(std::int64_t utc_ns, double lat_deg, double lon_deg, double speed_mps,
                       double course_deg) {
  const std::time_t seconds = static_cast<std::time_t>(utc_ns / 1'000'000'000LL);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  const double lat = std::fabs(lat_deg), lon = std::fabs(lon_deg);
  const double lat_min = (lat - std::floor(lat)) * 60.0, lon_min = (lon - std::floor(lon)) * 60.0;
  char body[128];
  std::snprintf(body, sizeof body,
                "GPRMC,%02d%02d%02d,A,%02d%07.4f,%c,%03d%07.4f,%c,%05.1f,%05.1f,%02d%02d%02d,,,A",
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(lat), lat_min,
                lat_deg >= 0 ? 'N' : 'S', static_cast<int>(lon), lon_min, lon_deg >= 0 ? 'E' : 'W',
                speed_mps / 0.514444, course_deg, tm.tm_mday, tm.tm_mon + 1, tm.tm_year % 100);
  std::uint8_t sum = 0;
  for (const char* c = body; *c; ++c) sum = static_cast<std::uint8_t>(sum ^ *c);
  char sentence[160];
  std::snprintf(sentence, sizeof sentence, "$%s*%02X", body, sum);
  return sentence;
}

}  // namespace zeus::lidar
