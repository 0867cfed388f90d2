// NMEA 0183 sentences as typed values, decoded from and encoded to the exact wire text.
// Talkers GP, GN, GL, GA, GB, BD, GQ (and any other two letters) are accepted for every type.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "zeus/gnss/types.hpp"

namespace zeus::gnss::nmea {

// Time of day in ns since 00:00 UTC; -1 when the field is empty.
struct Utc {
  std::int64_t time_of_day_ns = -1;
  bool valid() const { return time_of_day_ns >= 0; }
};
struct Date {
  int year = 0;  // four digits
  unsigned month = 0;
  unsigned day = 0;
  bool valid() const { return year > 0; }
};

struct Gga {
  Utc utc;
  double lat_deg = kUnknown;
  double lon_deg = kUnknown;
  int quality = 0;  // 0 none, 1 GPS, 2 DGPS, 3 PPS, 4 RTK fixed, 5 RTK float, 6 DR, 7 manual, 8 sim
  int satellites = -1;
  double hdop = kUnknown;
  double alt_msl_m = kUnknown;
  double geoid_sep_m = kUnknown;
  double diff_age_s = kUnknown;
  std::string station;
};

struct Rmc {
  Utc utc;
  bool active = false;  // status A
  double lat_deg = kUnknown;
  double lon_deg = kUnknown;
  double speed_knots = kUnknown;
  double course_deg = kUnknown;
  Date date;
  double magvar_deg = kUnknown;  // east positive
  char mode = 0;                 // A D E F M N P R S (NMEA 2.3+), 0 absent
};

struct Vtg {
  double course_true_deg = kUnknown;
  double course_magnetic_deg = kUnknown;
  double speed_knots = kUnknown;
  double speed_kmh = kUnknown;
  char mode = 0;
};

struct Gst {
  Utc utc;
  double rms_m = kUnknown;
  double major_m = kUnknown;
  double minor_m = kUnknown;
  double orientation_deg = kUnknown;  // of the major axis, from true north
  double lat_sigma_m = kUnknown;
  double lon_sigma_m = kUnknown;
  double alt_sigma_m = kUnknown;
};

struct Gsa {
  char selection = 0;  // M manual, A automatic
  int fix_mode = 0;    // 1 none, 2 2D, 3 3D; 0 empty
  std::vector<int> prns;
  double pdop = kUnknown;
  double hdop = kUnknown;
  double vdop = kUnknown;
  int system_id = -1;  // NMEA 4.1: 1 GPS 2 GLONASS 3 Galileo 4 BeiDou 5 QZSS
};

struct Satellite {
  int prn = 0;
  int elevation_deg = -1;
  int azimuth_deg = -1;
  int snr_dbhz = -1;
};

struct Gsv {
  int total_messages = 0;
  int message_number = 0;
  int satellites_in_view = 0;
  std::vector<Satellite> satellites;  // up to 4
  int signal_id = -1;                 // NMEA 4.1
};

struct Hdt {
  double heading_deg = kUnknown;
};

struct Zda {
  Utc utc;
  Date date;
  int zone_hours = 0;
  int zone_minutes = 0;
};

struct Gns {
  Utc utc;
  double lat_deg = kUnknown;
  double lon_deg = kUnknown;
  std::string mode;  // one letter per constellation (N A D P R F E M S)
  int satellites = -1;
  double hdop = kUnknown;
  double alt_msl_m = kUnknown;
  double geoid_sep_m = kUnknown;
  double diff_age_s = kUnknown;
  std::string station;
  char nav_status = 0;  // NMEA 4.1: S safe, C caution, U unsafe, V invalid
};

struct Gll {
  double lat_deg = kUnknown;
  double lon_deg = kUnknown;
  Utc utc;
  bool active = false;
  char mode = 0;
};

using Body = std::variant<Gga, Rmc, Vtg, Gst, Gsa, Gsv, Hdt, Zda, Gns, Gll>;

struct Sentence {
  std::string talker;  // "GP", "GN", ...
  Body body;
};

// Type of a sentence body: "GGA", "RMC", ...
std::string_view type_name(const Body& body);

struct DecodeError {
  std::string message;  // "GGA field 7 (satellites): 'x1' is not an integer"
};

enum class DecodeStatus : std::uint8_t { kDecoded, kUnsupported, kError };

struct DecodeResult {
  DecodeStatus status = DecodeStatus::kUnsupported;
  Sentence sentence;
  DecodeError error;
};

// Decodes one framed sentence ("$GPGGA,...*hh", checksum already verified by the framer).
// Proprietary and unknown types are kUnsupported; bad fields are kError with the field named.
DecodeResult decode(std::string_view text);

// Encodes to the full wire sentence "$<talker><type>,...*hh\r\n".
std::string encode(const Sentence& sentence);

}  // namespace zeus::gnss::nmea
