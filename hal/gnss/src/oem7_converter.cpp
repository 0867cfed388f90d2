#include "zeus/gnss/oem7_converter.hpp"

#include <cmath>
#include <numbers>

namespace zeus::gnss {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

double squared(double v) {
  return v * v;
}

void set_covariance(GnssFix& f, double east_sigma, double north_sigma, double up_sigma) {
  f.covariance_enu_m2 = {squared(east_sigma), 0, 0, 0, squared(north_sigma), 0, 0, 0,
                         squared(up_sigma)};
}

}  // namespace

FixType fix_type_from_oem7(std::uint32_t pos_type) {
  switch (pos_type) {
    case 0:
      return FixType::kNone;
    case 1:
    case 2:
      return FixType::kFixedPosition;
    case 16:
    case 53:
      return FixType::kAutonomous;
    case 17:
    case 54:
      return FixType::kDifferential;
    case 18:
    case 52:
      return FixType::kSbas;
    case 19:
    case 8:
      return FixType::kDeadReckoning;
    case 32:
    case 34:
    case 55:
      return FixType::kRtkFloat;
    case 48:
    case 49:
    case 50:
    case 51:
    case 56:
      return FixType::kRtkFixed;
    case 68:
    case 69:
    case 73:
    case 74:
    case 77:
    case 78:
    case 79:
    case 80:
      return FixType::kPpp;
    default:
      return FixType::kAutonomous;
  }
}

std::int64_t Oem7Converter::utc_ns(const oem7::Header& h) const {
  if (h.week == 0) return 0;
  return gps_to_utc_ns(h.week, h.ms / 1000.0,
                       gps_minus_utc_s_.value_or(options_.default_gps_minus_utc_s));
}

void Oem7Converter::add(const oem7::Message& message, std::int64_t stamp_ns, const Sink& sink) {
  const auto& h = message.header;
  const std::int64_t utc = utc_ns(h);
  auto emit = [&](const GnssSample& s) {
    if (sink) sink(s);
  };
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, oem7::BestPos>) {
          GnssFix f;
          f.protocol = Protocol::kOem7;
          f.oem7_message_id = oem7::kBestPos;
          f.stamp_ns = stamp_ns;
          f.utc_ns = utc;
          f.utc_has_date = utc != 0;
          const bool ok = m.sol_status == oem7::kSolComputed && m.pos_type != 0;
          f.type = ok ? fix_type_from_oem7(m.pos_type) : FixType::kNone;
          f.dimension = ok ? 3 : 1;
          f.lat_deg = m.lat_deg;
          f.lon_deg = m.lon_deg;
          f.alt_msl_m = m.height_msl_m;
          f.geoid_sep_m = m.undulation_m;
          f.alt_hae_m = m.height_msl_m + m.undulation_m;
          f.satellites_used = m.soln_svs;
          f.diff_age_s = m.diff_age_s;
          set_covariance(f, m.lon_sigma_m, m.lat_sigma_m, m.height_sigma_m);
          if (dop_) {
            f.hdop = dop_->hdop;
            f.vdop = dop_->vdop;
            f.pdop = dop_->pdop;
          }
          emit(f);
        } else if constexpr (std::is_same_v<T, oem7::BestVel>) {
          if (m.sol_status != oem7::kSolComputed) return;
          GnssVelocity v;
          v.protocol = Protocol::kOem7;
          v.stamp_ns = stamp_ns;
          v.utc_ns = utc;
          v.speed_mps = m.horizontal_speed_mps;
          v.course_rad = m.track_ground_deg * kDegToRad;
          v.east_mps = m.horizontal_speed_mps * std::sin(v.course_rad);
          v.north_mps = m.horizontal_speed_mps * std::cos(v.course_rad);
          v.up_mps = m.vertical_speed_mps;
          v.latency_s = m.latency_s;
          emit(v);
        } else if constexpr (std::is_same_v<T, oem7::Psrdop2>) {
          dop_ = m;
        } else if constexpr (std::is_same_v<T, oem7::Insstdev>) {
          ins_sigma_ = m;
        } else if constexpr (std::is_same_v<T, oem7::Inspvax> || std::is_same_v<T, oem7::Inspva>) {
          constexpr bool kX = std::is_same_v<T, oem7::Inspvax>;
          const bool good = m.ins_status == oem7::kInsSolutionGood ||
                            m.ins_status == 6 /* INS_SOLUTION_FREE */ ||
                            m.ins_status == 2 /* INS_HIGH_VARIANCE */;
          GnssFix f;
          f.protocol = Protocol::kOem7;
          f.oem7_message_id = kX ? std::uint16_t{oem7::kInspvax} : h.message_id;
          f.stamp_ns = stamp_ns;
          f.lat_deg = m.lat_deg;
          f.lon_deg = m.lon_deg;
          f.dimension = good ? 3 : 1;
          GnssAttitude a;
          a.stamp_ns = stamp_ns;
          a.roll_rad = m.roll_deg * kDegToRad;
          a.pitch_rad = m.pitch_deg * kDegToRad;
          a.azimuth_rad = m.azimuth_deg * kDegToRad;
          a.ins_status = m.ins_status;
          if constexpr (kX) {
            f.utc_ns = utc;
            f.alt_msl_m = m.height_msl_m;
            f.geoid_sep_m = m.undulation_m;
            f.alt_hae_m = m.height_msl_m + m.undulation_m;
            f.type = good ? fix_type_from_oem7(m.pos_type) : FixType::kNone;
            set_covariance(f, m.lon_sigma_m, m.lat_sigma_m, m.height_sigma_m);
            a.sigma_rad = {m.roll_sigma_deg * kDegToRad, m.pitch_sigma_deg * kDegToRad,
                           m.azimuth_sigma_deg * kDegToRad};
          } else {
            f.utc_ns = gps_to_utc_ns(static_cast<int>(m.week), m.seconds,
                                     gps_minus_utc_s_.value_or(options_.default_gps_minus_utc_s));
            f.alt_hae_m = m.height_hae_m;
            f.type = good ? FixType::kDeadReckoning : FixType::kNone;
            if (ins_sigma_) {
              set_covariance(f, ins_sigma_->lon_sigma_m, ins_sigma_->lat_sigma_m,
                             ins_sigma_->height_sigma_m);
              a.sigma_rad = {ins_sigma_->roll_sigma_deg * kDegToRad,
                             ins_sigma_->pitch_sigma_deg * kDegToRad,
                             ins_sigma_->azimuth_sigma_deg * kDegToRad};
            }
          }
          f.utc_has_date = f.utc_ns != 0;
          a.utc_ns = f.utc_ns;
          GnssVelocity v;
          v.protocol = Protocol::kOem7;
          v.stamp_ns = stamp_ns;
          v.utc_ns = f.utc_ns;
          v.east_mps = m.east_mps;
          v.north_mps = m.north_mps;
          v.up_mps = m.up_mps;
          v.speed_mps = std::hypot(m.east_mps, m.north_mps);
          v.course_rad = std::atan2(m.east_mps, m.north_mps);
          if (v.course_rad < 0) v.course_rad += 2 * std::numbers::pi;
          emit(f);
          emit(v);
          emit(a);
        } else if constexpr (std::is_same_v<T, oem7::Corrimus>) {
          if (m.imu_data_count == 0) return;
          const double scale = options_.imu_rate_hz / m.imu_data_count;
          GnssImu imu;
          imu.stamp_ns = stamp_ns;
          imu.utc_ns = utc;
          imu.angular_rate_radps = {m.pitch_rate * scale, m.roll_rate * scale, m.yaw_rate * scale};
          imu.accel_mps2 = {m.lateral_acc * scale, m.longitudinal_acc * scale,
                            m.vertical_acc * scale};
          emit(imu);
        } else if constexpr (std::is_same_v<T, oem7::Heading2>) {
          if (m.sol_status != oem7::kSolComputed) return;
          GnssHeading hd;
          hd.protocol = Protocol::kOem7;
          hd.stamp_ns = stamp_ns;
          hd.utc_ns = utc;
          hd.heading_rad = m.heading_deg * kDegToRad;
          hd.pitch_rad = m.pitch_deg * kDegToRad;
          hd.heading_sigma_rad = m.heading_sigma_deg * kDegToRad;
          hd.pitch_sigma_rad = m.pitch_sigma_deg * kDegToRad;
          hd.baseline_m = m.length_m;
          emit(hd);
        } else if constexpr (std::is_same_v<T, oem7::Time>) {
          GnssTime t;
          t.protocol = Protocol::kOem7;
          t.stamp_ns = stamp_ns;
          t.gps_week = h.week;
          t.gps_seconds_of_week = h.ms / 1000.0;
          t.valid = m.utc_status == 1 && m.clock_status == 0;
          t.utc_offset_s = -m.utc_offset_s;
          if (t.valid) gps_minus_utc_s_ = -m.utc_offset_s;
          t.utc_ns = utc_from_civil_ns(m.utc_year, m.utc_month, m.utc_day, m.utc_hour, m.utc_minute,
                                       m.utc_ms);
          emit(t);
        }
      },
      message.body);
}

}  // namespace zeus::gnss
