// NovAtel OEM7 logs as typed values. Every layout is written once (src/oem7_layouts.hpp) and
// drives four codecs: binary long header (AA 44 12), binary short header (AA 44 13), ASCII
// (#NAMEA,...;...*crc) and short ASCII (%NAMEA,...;...*crc). Unknown messages are framed and
// CRC-checked, then skipped by length.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "zeus/gnss/framer.hpp"

namespace zeus::gnss::oem7 {

enum MessageId : std::uint16_t {
  kRxStatus = 93,
  kBestPos = 42,
  kBestVel = 99,
  kTime = 101,
  kInspva = 507,
  kInspvas = 508,
  kBestUtm = 726,
  kPsrdop2 = 1163,
  kHeading2 = 1335,
  kInspvax = 1465,
  kInsstdev = 2051,
  kCorrimus = 2264,
};

// Solution status, position type and INS status values used by the conversions.
inline constexpr std::uint32_t kSolComputed = 0;
inline constexpr std::uint32_t kInsSolutionGood = 3;

struct Header {
  std::uint16_t message_id = 0;
  std::uint8_t message_type = 0;  // bit 7: response; bits 5-6: 0 binary, 1 ASCII
  std::uint8_t port = 0x20;       // COM1
  std::uint16_t sequence = 0;
  std::uint8_t idle_time = 0;      // 0..200 = 0..100 %
  std::uint8_t time_status = 180;  // FINESTEERING
  std::uint16_t week = 0;
  std::uint32_t ms = 0;  // GPS milliseconds of week
  std::uint32_t receiver_status = 0;
  std::uint16_t reserved = 0;
  std::uint16_t sw_version = 0;
};

struct BestPos {
  std::uint32_t sol_status = kSolComputed;
  std::uint32_t pos_type = 16;  // SINGLE
  double lat_deg = 0;
  double lon_deg = 0;
  double height_msl_m = 0;
  float undulation_m = 0;
  std::uint32_t datum = 61;  // WGS84
  float lat_sigma_m = 0;
  float lon_sigma_m = 0;
  float height_sigma_m = 0;
  std::array<char, 4> station{};
  float diff_age_s = 0;
  float sol_age_s = 0;
  std::uint8_t svs = 0;
  std::uint8_t soln_svs = 0;
  std::uint8_t soln_l1_svs = 0;
  std::uint8_t soln_multi_svs = 0;
  std::uint8_t reserved = 0;
  std::uint8_t ext_sol_status = 0;
  std::uint8_t galileo_beidou_mask = 0;
  std::uint8_t gps_glonass_mask = 0;
};

struct BestVel {
  std::uint32_t sol_status = kSolComputed;
  std::uint32_t vel_type = 16;
  float latency_s = 0;
  float age_s = 0;
  double horizontal_speed_mps = 0;
  double track_ground_deg = 0;
  double vertical_speed_mps = 0;
  float reserved = 0;
};

struct Psrdop2 {
  float gdop = 0;
  float pdop = 0;
  float hdop = 0;
  float vdop = 0;
  struct SystemTdop {
    std::uint32_t system = 0;  // 0 GPS, 1 GLONASS, 2 Galileo, 3 BeiDou, 4 NavIC, 99 auto
    float tdop = 0;
  };
  std::vector<SystemTdop> systems;
};

struct Inspvax {
  std::uint32_t ins_status = kInsSolutionGood;
  std::uint32_t pos_type = 56;  // INS_RTKFIXED
  double lat_deg = 0;
  double lon_deg = 0;
  double height_msl_m = 0;
  float undulation_m = 0;
  double north_mps = 0;
  double east_mps = 0;
  double up_mps = 0;
  double roll_deg = 0;
  double pitch_deg = 0;
  double azimuth_deg = 0;
  float lat_sigma_m = 0;
  float lon_sigma_m = 0;
  float height_sigma_m = 0;
  float north_sigma_mps = 0;
  float east_sigma_mps = 0;
  float up_sigma_mps = 0;
  float roll_sigma_deg = 0;
  float pitch_sigma_deg = 0;
  float azimuth_sigma_deg = 0;
  std::uint32_t ext_sol_status = 0;
  std::uint16_t time_since_update_s = 0;
};

// INSPVA (long header) and INSPVAS (short header) share this body.
struct Inspva {
  std::uint32_t week = 0;
  double seconds = 0;
  double lat_deg = 0;
  double lon_deg = 0;
  double height_hae_m = 0;  // ellipsoidal
  double north_mps = 0;
  double east_mps = 0;
  double up_mps = 0;
  double roll_deg = 0;
  double pitch_deg = 0;
  double azimuth_deg = 0;
  std::uint32_t ins_status = kInsSolutionGood;
};

struct Insstdev {
  float lat_sigma_m = 0;
  float lon_sigma_m = 0;
  float height_sigma_m = 0;
  float north_sigma_mps = 0;
  float east_sigma_mps = 0;
  float up_sigma_mps = 0;
  float roll_sigma_deg = 0;
  float pitch_sigma_deg = 0;
  float azimuth_sigma_deg = 0;
  std::uint32_t ext_sol_status = 0;
  std::uint16_t time_since_update_s = 0;
  std::uint16_t reserved1 = 0;
  std::uint32_t reserved2 = 0;
  std::uint32_t reserved3 = 0;
};

// Sums of IMU increments over imu_data_count samples (rad, m/s): multiply by the IMU rate and
// divide by the count for rad/s and m/s^2. Axes: x right (pitch), y forward (roll), z up (yaw).
struct Corrimus {
  std::uint32_t imu_data_count = 0;
  double pitch_rate = 0;
  double roll_rate = 0;
  double yaw_rate = 0;
  double lateral_acc = 0;
  double longitudinal_acc = 0;
  double vertical_acc = 0;
  std::uint32_t reserved1 = 0;
  std::uint32_t reserved2 = 0;
};

struct Heading2 {
  std::uint32_t sol_status = kSolComputed;
  std::uint32_t pos_type = 50;  // NARROW_INT
  float length_m = 0;
  float heading_deg = 0;
  float pitch_deg = 0;
  float reserved = 0;
  float heading_sigma_deg = 0;
  float pitch_sigma_deg = 0;
  std::array<char, 4> rover_id{};
  std::array<char, 4> master_id{};
  std::uint8_t svs = 0;
  std::uint8_t soln_svs = 0;
  std::uint8_t obs = 0;
  std::uint8_t multi = 0;
  std::uint8_t sol_source = 0;
  std::uint8_t ext_sol_status = 0;
  std::uint8_t galileo_beidou_mask = 0;
  std::uint8_t gps_glonass_mask = 0;
};

struct Time {
  std::uint32_t clock_status = 0;  // VALID
  double offset_s = 0;             // receiver clock offset from GPS
  double offset_sigma_s = 0;
  double utc_offset_s = 0;  // UTC - GPS (negative leap seconds: -18)
  std::uint32_t utc_year = 0;
  std::uint8_t utc_month = 0;
  std::uint8_t utc_day = 0;
  std::uint8_t utc_hour = 0;
  std::uint8_t utc_minute = 0;
  std::uint32_t utc_ms = 0;
  std::uint32_t utc_status = 1;  // VALID
};

using Body =
    std::variant<BestPos, BestVel, Psrdop2, Inspvax, Inspva, Insstdev, Corrimus, Heading2, Time>;

struct Message {
  Header header;
  Body body;
};

std::uint16_t message_id(const Body& body);
std::string_view message_name(std::uint16_t id);  // "BESTPOS"; empty when unknown

enum class DecodeStatus : std::uint8_t { kDecoded, kUnsupported, kError };

struct DecodeResult {
  DecodeStatus status = DecodeStatus::kUnsupported;
  Message message;
  std::uint16_t message_id = 0;
  std::string error;  // "BESTPOS field 3 (lat): ..." or "INSPVAX: body 100 bytes, need 126"
};

// Decodes a frame from the Framer (CRC already verified).
DecodeResult decode(const Frame& frame);

// Full wire frames, CRC included. Short forms carry only week and milliseconds.
std::vector<std::uint8_t> encode_binary(const Message& message);
std::vector<std::uint8_t> encode_short_binary(const Message& message);
std::string encode_ascii(const Message& message);        // "#NAMEA,...*crc\r\n"
std::string encode_short_ascii(const Message& message);  // "%NAMEA,...*crc\r\n"

}  // namespace zeus::gnss::oem7
