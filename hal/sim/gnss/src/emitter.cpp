#include "zeus/gnss_sim/emitter.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "zeus/gnss/nmea.hpp"
#include "zeus/gnss/oem7.hpp"
#include "zeus/gnss/types.hpp"

namespace zeus::gnss_sim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kMpsToKnots = 3600.0 / 1852.0;
constexpr std::int64_t kDayNs = 86'400'000'000'000;
constexpr double kGeoidSepM = -35.5;  // Toronto's geoid is ~36 m below the ellipsoid

void append(std::vector<std::uint8_t>& out, const std::string& s) {
  out.insert(out.end(), s.begin(), s.end());
}
void append(std::vector<std::uint8_t>& out, const std::vector<std::uint8_t>& b) {
  out.insert(out.end(), b.begin(), b.end());
}

// Civil date of a day count since 1970.
gnss::nmea::Date civil_from_days(std::int64_t z) {
  using namespace std::chrono;
  const year_month_day date{sys_days{days{z}}};
  return {static_cast<int>(date.year()), static_cast<unsigned>(date.month()),
          static_cast<unsigned>(date.day())};
}

double course_deg(const TrajectoryPoint& p) {
  double c = std::atan2(p.east_mps, p.north_mps) * kRadToDeg;
  return c < 0 ? c + 360.0 : c;
}

int gga_quality(FixKind kind) {
  switch (kind) {
    case FixKind::kNone:
      return 0;
    case FixKind::kSingle:
      return 1;
    case FixKind::kFloat:
      return 5;
    case FixKind::kRtkFixed:
      return 4;
  }
  return 0;
}

// NMEA 2.3 mode indicator: N none, A autonomous, F float RTK, R fixed RTK.
char nmea_mode(FixKind kind) {
  switch (kind) {
    case FixKind::kNone:
      return 'N';
    case FixKind::kSingle:
      return 'A';
    case FixKind::kFloat:
      return 'F';
    case FixKind::kRtkFixed:
      return 'R';
  }
  return 'N';
}

constexpr std::uint32_t kSolInsufficientObs = 1;  // OEM7 solution status INSUFFICIENT_OBS

// INSPVAX position types: NONE 0, INS_PSRSP 53, INS_RTKFLOAT 55, INS_RTKFIXED 56.
std::uint32_t ins_pos_type(FixKind kind) {
  switch (kind) {
    case FixKind::kNone:
      return 0;
    case FixKind::kSingle:
      return 53;
    case FixKind::kFloat:
      return 55;
    case FixKind::kRtkFixed:
      return 56;
  }
  return 0;
}

// OEM7 position/velocity types: NONE 0, SINGLE 16, NARROW_FLOAT 34, NARROW_INT 50.
std::uint32_t oem7_pos_type(FixKind kind) {
  switch (kind) {
    case FixKind::kNone:
      return 0;
    case FixKind::kSingle:
      return 16;
    case FixKind::kFloat:
      return 34;
    case FixKind::kRtkFixed:
      return 50;
  }
  return 0;
}

}  // namespace

const char* to_string(FixKind kind) {
  switch (kind) {
    case FixKind::kNone:
      return "none";
    case FixKind::kSingle:
      return "single";
    case FixKind::kFloat:
      return "float";
    case FixKind::kRtkFixed:
      return "rtk_fixed";
  }
  return "?";
}

WireProtocol parse_protocol(const std::string& text) {
  if (text == "nmea") return WireProtocol::kNmea;
  if (text == "oem7-binary") return WireProtocol::kOem7Binary;
  if (text == "oem7-ascii") return WireProtocol::kOem7Ascii;
  throw std::invalid_argument("protocol '" + text + "' is not nmea, oem7-binary or oem7-ascii");
}

std::vector<std::uint8_t> Emitter::epoch(const TrajectoryPoint& p, std::int64_t utc_ns) {
  return epoch(p, utc_ns,
               {FixKind::kRtkFixed, options_.sigma_m, options_.satellites, options_.hdop});
}

std::vector<std::uint8_t> Emitter::epoch(const TrajectoryPoint& p, std::int64_t utc_ns,
                                         const Solution& solution) {
  return options_.protocol == WireProtocol::kNmea ? nmea(p, utc_ns, solution)
                                                  : oem7(p, utc_ns, solution);
}

std::vector<std::uint8_t> Emitter::nmea(const TrajectoryPoint& p, std::int64_t utc_ns,
                                        const Solution& s) const {
  namespace n = gnss::nmea;
  const n::Utc utc{utc_ns % kDayNs};
  const n::Date date = civil_from_days(utc_ns / kDayNs);
  const double speed = std::hypot(p.east_mps, p.north_mps);
  std::vector<std::uint8_t> out;
  auto put = [&](n::Body body) { append(out, n::encode({options_.talker, std::move(body)})); };

  const bool fix = s.kind != FixKind::kNone;
  n::Gga gga;
  gga.utc = utc;
  if (fix) {
    gga.lat_deg = p.lat_deg;
    gga.lon_deg = p.lon_deg;
    gga.alt_msl_m = p.alt_hae_m - kGeoidSepM;
    gga.geoid_sep_m = kGeoidSepM;
    gga.hdop = s.hdop;
  }
  gga.quality = gga_quality(s.kind);
  gga.satellites = fix ? s.satellites : 0;
  put(gga);
  n::Gsa gsa;
  gsa.selection = 'A';
  gsa.fix_mode = fix ? 3 : 1;
  if (fix) {
    for (int prn = 1; prn <= std::min(s.satellites, 12); ++prn) gsa.prns.push_back(prn);
    gsa.pdop = s.hdop * 1.5;
    gsa.hdop = s.hdop;
    gsa.vdop = s.hdop * 1.1;
  }
  put(gsa);
  if (fix) {
    n::Gst gst;
    gst.utc = utc;
    gst.rms_m = s.sigma_m;
    gst.major_m = s.sigma_m;
    gst.minor_m = s.sigma_m;
    gst.orientation_deg = 0;
    gst.lat_sigma_m = s.sigma_m;
    gst.lon_sigma_m = s.sigma_m;
    gst.alt_sigma_m = 2 * s.sigma_m;
    put(gst);
  }
  n::Rmc rmc;
  rmc.utc = utc;
  rmc.active = fix;
  if (fix) {
    rmc.lat_deg = p.lat_deg;
    rmc.lon_deg = p.lon_deg;
    rmc.speed_knots = speed * kMpsToKnots;
    rmc.course_deg = course_deg(p);
  }
  rmc.date = date;
  rmc.mode = nmea_mode(s.kind);
  put(rmc);
  if (fix) {
    n::Vtg vtg;
    vtg.course_true_deg = course_deg(p);
    vtg.speed_knots = speed * kMpsToKnots;
    vtg.speed_kmh = speed * 3.6;
    vtg.mode = nmea_mode(s.kind);
    put(vtg);
    put(n::Hdt{p.heading_rad * kRadToDeg});
  }
  n::Zda zda;
  zda.utc = utc;
  zda.date = date;
  put(zda);
  return out;
}

std::vector<std::uint8_t> Emitter::oem7(const TrajectoryPoint& p, std::int64_t utc_ns,
                                        const Solution& s) {
  namespace o = gnss::oem7;
  // GPS time of this epoch.
  constexpr std::int64_t kGpsEpochNs = 3657LL * kDayNs;
  const std::int64_t gps_ns =
      utc_ns - kGpsEpochNs + static_cast<std::int64_t>(options_.gps_minus_utc_s * 1e9);
  const auto week = static_cast<std::uint16_t>(gps_ns / (604800LL * 1'000'000'000));
  const auto ms = static_cast<std::uint32_t>(gps_ns % (604800LL * 1'000'000'000) / 1'000'000);
  const bool ascii = options_.protocol == WireProtocol::kOem7Ascii;
  std::vector<std::uint8_t> out;
  auto put = [&](o::Body body, bool short_header = false) {
    o::Message m;
    m.header.week = week;
    m.header.ms = ms;
    m.header.sequence = sequence_++;
    if (short_header && std::holds_alternative<o::Inspva>(body)) m.header.message_id = o::kInspvas;
    m.body = std::move(body);
    if (ascii) {
      append(out, short_header ? o::encode_short_ascii(m) : o::encode_ascii(m));
    } else {
      append(out, short_header ? o::encode_short_binary(m) : o::encode_binary(m));
    }
  };
  const auto sigma = static_cast<float>(s.sigma_m);
  const bool fix = s.kind != FixKind::kNone;
  const double speed = std::hypot(p.east_mps, p.north_mps);
  const double alt_msl = p.alt_hae_m - kGeoidSepM;

  o::BestPos pos;
  if (!fix) pos.sol_status = kSolInsufficientObs;
  pos.pos_type = oem7_pos_type(s.kind);
  pos.lat_deg = p.lat_deg;
  pos.lon_deg = p.lon_deg;
  pos.height_msl_m = alt_msl;
  pos.undulation_m = static_cast<float>(kGeoidSepM);
  pos.lat_sigma_m = sigma;
  pos.lon_sigma_m = sigma;
  pos.height_sigma_m = 2 * sigma;
  pos.station = {'0', 0, 0, 0};
  pos.svs = static_cast<std::uint8_t>(s.satellites);
  pos.soln_svs = static_cast<std::uint8_t>(fix ? s.satellites : 0);
  pos.soln_l1_svs = pos.soln_svs;
  pos.soln_multi_svs = pos.soln_svs;
  put(pos);
  o::BestVel vel;
  if (!fix) vel.sol_status = kSolInsufficientObs;
  vel.vel_type = oem7_pos_type(s.kind);
  vel.latency_s = 0.02F;
  vel.horizontal_speed_mps = speed;
  vel.track_ground_deg = course_deg(p);
  vel.vertical_speed_mps = p.up_mps;
  put(vel);
  o::Psrdop2 dop;
  dop.gdop = static_cast<float>(s.hdop * 1.8);
  dop.pdop = static_cast<float>(s.hdop * 1.5);
  dop.hdop = static_cast<float>(s.hdop);
  dop.vdop = static_cast<float>(s.hdop * 1.1);
  dop.systems = {{0, 0.6F}, {1, 0.7F}};
  put(dop);
  o::Heading2 hdg;
  hdg.length_m = 1.5F;
  hdg.heading_deg = static_cast<float>(p.heading_rad * kRadToDeg);
  hdg.heading_sigma_deg = 0.1F;
  hdg.pitch_sigma_deg = 0.2F;
  hdg.svs = pos.svs;
  hdg.soln_svs = pos.svs;
  put(hdg);
  o::Inspvax ins;
  ins.pos_type = ins_pos_type(s.kind);
  ins.lat_deg = p.lat_deg;
  ins.lon_deg = p.lon_deg;
  ins.height_msl_m = alt_msl;
  ins.undulation_m = static_cast<float>(kGeoidSepM);
  ins.north_mps = p.north_mps;
  ins.east_mps = p.east_mps;
  ins.up_mps = p.up_mps;
  ins.azimuth_deg = p.heading_rad * kRadToDeg;
  ins.lat_sigma_m = sigma;
  ins.lon_sigma_m = sigma;
  ins.height_sigma_m = 2 * sigma;
  ins.roll_sigma_deg = 0.01F;
  ins.pitch_sigma_deg = 0.01F;
  ins.azimuth_sigma_deg = 0.05F;
  put(ins);
  o::Corrimus imu;
  imu.imu_data_count = 125;  // one second of a 125 Hz IMU summed: values read as rad/s, m/s^2
  imu.yaw_rate = p.yaw_rate_radps;
  imu.lateral_acc = speed * p.yaw_rate_radps;  // centripetal, toward the centre (left = -x)
  put(imu, true);
  if (ms % 1000 == 0) {
    o::Time t;
    t.utc_offset_s = -options_.gps_minus_utc_s;
    const auto d = civil_from_days(utc_ns / kDayNs);
    const std::int64_t tod_ms = utc_ns % kDayNs / 1'000'000;
    t.utc_year = static_cast<std::uint32_t>(d.year);
    t.utc_month = static_cast<std::uint8_t>(d.month);
    t.utc_day = static_cast<std::uint8_t>(d.day);
    t.utc_hour = static_cast<std::uint8_t>(tod_ms / 3'600'000);
    t.utc_minute = static_cast<std::uint8_t>(tod_ms / 60'000 % 60);
    t.utc_ms = static_cast<std::uint32_t>(tod_ms % 60'000);
    put(t);
  }
  return out;
}

}  // namespace zeus::gnss_sim
