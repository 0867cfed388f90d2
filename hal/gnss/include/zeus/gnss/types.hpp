// What the GNSS driver outputs, whatever the receiver speaks (NMEA 0183 or NovAtel OEM7).
// SI units inside: metres, m/s, radians; angles of course/heading are clockwise from true
// north. NaN means "the receiver did not report it".
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <variant>

namespace zeus::gnss {

inline constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

enum class FixType : std::uint8_t {
  kNone,           // no position
  kAutonomous,     // single point (GGA quality 1, OEM7 SINGLE)
  kDifferential,   // DGPS / PSRDIFF
  kSbas,           // WAAS/EGNOS
  kRtkFloat,       // carrier phase, float ambiguities
  kRtkFixed,       // carrier phase, fixed ambiguities
  kPpp,            // precise point positioning
  kDeadReckoning,  // INS / estimated only
  kFixedPosition,  // operator-entered (base station)
  kSimulated,
};
const char* to_string(FixType type);

enum class Protocol : std::uint8_t { kNmea, kOem7 };

struct GnssFix {
  std::int64_t stamp_ns = 0;  // host monotonic time the last byte arrived
  std::int64_t utc_ns = 0;    // receiver UTC (ns since 1970); 0 = not known
  bool utc_has_date = false;  // false: utc_ns is only the time of day
  double lat_deg = kUnknown;
  double lon_deg = kUnknown;
  double alt_msl_m = kUnknown;    // above mean sea level (geoid)
  double alt_hae_m = kUnknown;    // above the WGS84 ellipsoid
  double geoid_sep_m = kUnknown;  // geoid above ellipsoid (undulation)
  FixType type = FixType::kNone;
  std::uint8_t dimension = 0;  // 0 unknown, 1 no fix, 2 = 2D, 3 = 3D (gpsd's "mode")
  int satellites_used = -1;
  double hdop = kUnknown;
  double vdop = kUnknown;
  double pdop = kUnknown;
  // Position covariance in the local East-North-Up frame, m^2, row-major. NaN when unknown.
  std::array<double, 9> covariance_enu_m2{kUnknown, 0, 0, 0, kUnknown, 0, 0, 0, kUnknown};
  double diff_age_s = kUnknown;
  Protocol protocol = Protocol::kNmea;
  std::uint16_t oem7_message_id = 0;  // 42 BESTPOS, 1465 INSPVAX, 507/508 INSPVA(S); 0 NMEA
};

struct GnssVelocity {
  std::int64_t stamp_ns = 0;
  std::int64_t utc_ns = 0;
  double speed_mps = kUnknown;   // horizontal
  double course_rad = kUnknown;  // over ground, true
  double east_mps = kUnknown;
  double north_mps = kUnknown;
  double up_mps = kUnknown;
  double latency_s = kUnknown;  // OEM7: how old the velocity is at its time stamp
  Protocol protocol = Protocol::kNmea;
};

struct GnssHeading {
  std::int64_t stamp_ns = 0;
  std::int64_t utc_ns = 0;
  double heading_rad = kUnknown;  // true, of the antenna baseline (or INS azimuth)
  double pitch_rad = kUnknown;
  double heading_sigma_rad = kUnknown;
  double pitch_sigma_rad = kUnknown;
  double baseline_m = kUnknown;
  Protocol protocol = Protocol::kNmea;
};

struct GnssTime {
  std::int64_t stamp_ns = 0;
  std::int64_t utc_ns = 0;  // ns since 1970
  int gps_week = -1;        // -1 when unknown
  double gps_seconds_of_week = kUnknown;
  double utc_offset_s = kUnknown;  // GPS - UTC (leap seconds), when reported
  bool valid = false;
  Protocol protocol = Protocol::kNmea;
};

// INS attitude (OEM7 INSPVAX/INSPVAS): body frame relative to local level.
struct GnssAttitude {
  std::int64_t stamp_ns = 0;
  std::int64_t utc_ns = 0;
  double roll_rad = kUnknown;
  double pitch_rad = kUnknown;
  double azimuth_rad = kUnknown;                                  // clockwise from true north
  std::array<double, 3> sigma_rad{kUnknown, kUnknown, kUnknown};  // roll, pitch, azimuth
  std::uint32_t ins_status = 0;  // OEM7 enum (3 = INS_SOLUTION_GOOD)
};

// IMU rates and accelerations (OEM7 CORRIMUS), vehicle frame x right, y forward, z up.
struct GnssImu {
  std::int64_t stamp_ns = 0;
  std::int64_t utc_ns = 0;
  std::array<double, 3> angular_rate_radps{kUnknown, kUnknown, kUnknown};
  std::array<double, 3> accel_mps2{kUnknown, kUnknown, kUnknown};
};

// A fix in the configured local East-North-Up frame, bias-corrected (GnssDriver adds it right
// after each GnssFix when a local frame is configured).
struct GnssLocalPosition {
  std::int64_t stamp_ns = 0;
  std::int64_t utc_ns = 0;
  double east_m = kUnknown;
  double north_m = kUnknown;
  double up_m = kUnknown;
  std::array<double, 9> covariance_enu_m2{kUnknown, 0, 0, 0, kUnknown, 0, 0, 0, kUnknown};
  FixType type = FixType::kNone;
};

using GnssSample = std::variant<GnssFix, GnssVelocity, GnssHeading, GnssTime, GnssAttitude, GnssImu,
                                GnssLocalPosition>;

// The years a UTC time in zeus may fall in: int64 nanoseconds since 1970 end in April 2262.
inline constexpr int kFirstUtcYear = 1970;
inline constexpr int kLastUtcYear = 2261;

// GPS time (week + seconds) to UTC ns; GPS is ahead of UTC by `gps_minus_utc_s` (18 since 2017).
// 0, the "unknown" of every utc_ns, when the week, the seconds of week or the offset (a corrupt
// log can carry any) do not make a time within kFirstUtcYear..kLastUtcYear.
std::int64_t gps_to_utc_ns(int week, double seconds_of_week, double gps_minus_utc_s = 18.0);
// Days since 1970-01-01 of a proleptic Gregorian date.
std::int64_t days_from_civil(int year, unsigned month, unsigned day);
// UTC ns of a calendar date and time of day; 0 (unknown) when a field is out of its range or the
// year outside kFirstUtcYear..kLastUtcYear. `ms` may reach 60999 (a leap second).
std::int64_t utc_from_civil_ns(std::int64_t year, unsigned month, unsigned day, unsigned hour,
                               unsigned minute, std::int64_t ms);

}  // namespace zeus::gnss
