// The one definition of each OEM7 log body: field order, type, ASCII form. Four visitors walk
// these (binary read/write, ASCII read/write), so a layout can never disagree with itself.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <utility>

#include "zeus/gnss/oem7.hpp"

namespace zeus::gnss::oem7::detail {

struct EnumEntry {
  std::uint32_t value;
  std::string_view name;
};
using EnumTable = std::span<const EnumEntry>;

extern const EnumTable kSolStatus;
extern const EnumTable kPosType;
extern const EnumTable kInsStatus;
extern const EnumTable kDatum;
extern const EnumTable kClockStatus;
extern const EnumTable kUtcStatus;
extern const EnumTable kSystem;
extern const EnumTable kTimeStatus;

std::string_view enum_name(EnumTable table, std::uint32_t value);  // empty when absent
bool enum_value(EnumTable table, std::string_view name, std::uint32_t& value);

class LayoutError : public std::exception {
 public:
  explicit LayoutError(std::string message) : message_(std::move(message)) {}
  const char* what() const noexcept override { return message_.c_str(); }

 private:
  std::string message_;
};

template <class V>
void layout(V& v, BestPos& m) {
  v.enumeration("solution status", m.sol_status, kSolStatus);
  v.enumeration("position type", m.pos_type, kPosType);
  v.f64("lat", m.lat_deg, 11);
  v.f64("lon", m.lon_deg, 11);
  v.f64("height", m.height_msl_m, 4);
  v.f32("undulation", m.undulation_m, 4);
  v.enumeration("datum", m.datum, kDatum);
  v.f32("lat sigma", m.lat_sigma_m, 4);
  v.f32("lon sigma", m.lon_sigma_m, 4);
  v.f32("height sigma", m.height_sigma_m, 4);
  v.chars("station id", m.station);
  v.f32("differential age", m.diff_age_s, 3);
  v.f32("solution age", m.sol_age_s, 3);
  v.u8("#SVs", m.svs);
  v.u8("#solution SVs", m.soln_svs);
  v.u8("#L1 SVs", m.soln_l1_svs);
  v.u8("#multi SVs", m.soln_multi_svs);
  v.hex8("reserved", m.reserved);
  v.hex8("extended solution status", m.ext_sol_status);
  v.hex8("Galileo/BeiDou mask", m.galileo_beidou_mask);
  v.hex8("GPS/GLONASS mask", m.gps_glonass_mask);
}

template <class V>
void layout(V& v, BestVel& m) {
  v.enumeration("solution status", m.sol_status, kSolStatus);
  v.enumeration("velocity type", m.vel_type, kPosType);
  v.f32("latency", m.latency_s, 3);
  v.f32("age", m.age_s, 3);
  v.f64("horizontal speed", m.horizontal_speed_mps, 4);
  v.f64("track over ground", m.track_ground_deg, 6);
  v.f64("vertical speed", m.vertical_speed_mps, 4);
  v.f32("reserved", m.reserved, 1);
}

template <class V>
void layout(V& v, Psrdop2& m) {
  v.f32("GDOP", m.gdop, 4);
  v.f32("PDOP", m.pdop, 4);
  v.f32("HDOP", m.hdop, 4);
  v.f32("VDOP", m.vdop, 4);
  auto count = static_cast<std::uint32_t>(m.systems.size());
  v.u32("#systems", count);
  if constexpr (V::kReads) {
    if (count > 16) v.fail("#systems", "is more than 16");
    m.systems.resize(count);
  }
  for (auto& s : m.systems) {
    v.enumeration("system", s.system, kSystem);
    v.f32("TDOP", s.tdop, 4);
  }
}

template <class V>
void layout(V& v, Inspvax& m) {
  v.enumeration("INS status", m.ins_status, kInsStatus);
  v.enumeration("position type", m.pos_type, kPosType);
  v.f64("lat", m.lat_deg, 11);
  v.f64("lon", m.lon_deg, 11);
  v.f64("height", m.height_msl_m, 4);
  v.f32("undulation", m.undulation_m, 4);
  v.f64("north velocity", m.north_mps, 4);
  v.f64("east velocity", m.east_mps, 4);
  v.f64("up velocity", m.up_mps, 4);
  v.f64("roll", m.roll_deg, 9);
  v.f64("pitch", m.pitch_deg, 9);
  v.f64("azimuth", m.azimuth_deg, 9);
  v.f32("lat sigma", m.lat_sigma_m, 4);
  v.f32("lon sigma", m.lon_sigma_m, 4);
  v.f32("height sigma", m.height_sigma_m, 4);
  v.f32("north velocity sigma", m.north_sigma_mps, 4);
  v.f32("east velocity sigma", m.east_sigma_mps, 4);
  v.f32("up velocity sigma", m.up_sigma_mps, 4);
  v.f32("roll sigma", m.roll_sigma_deg, 4);
  v.f32("pitch sigma", m.pitch_sigma_deg, 4);
  v.f32("azimuth sigma", m.azimuth_sigma_deg, 4);
  v.hex32("extended solution status", m.ext_sol_status);
  v.u16("time since update", m.time_since_update_s);
}

template <class V>
void layout(V& v, Inspva& m) {
  v.u32("week", m.week);
  v.f64("seconds", m.seconds, 3);
  v.f64("lat", m.lat_deg, 11);
  v.f64("lon", m.lon_deg, 11);
  v.f64("height", m.height_hae_m, 4);
  v.f64("north velocity", m.north_mps, 4);
  v.f64("east velocity", m.east_mps, 4);
  v.f64("up velocity", m.up_mps, 4);
  v.f64("roll", m.roll_deg, 9);
  v.f64("pitch", m.pitch_deg, 9);
  v.f64("azimuth", m.azimuth_deg, 9);
  v.enumeration("INS status", m.ins_status, kInsStatus);
}

template <class V>
void layout(V& v, Insstdev& m) {
  v.f32("lat sigma", m.lat_sigma_m, 4);
  v.f32("lon sigma", m.lon_sigma_m, 4);
  v.f32("height sigma", m.height_sigma_m, 4);
  v.f32("north velocity sigma", m.north_sigma_mps, 4);
  v.f32("east velocity sigma", m.east_sigma_mps, 4);
  v.f32("up velocity sigma", m.up_sigma_mps, 4);
  v.f32("roll sigma", m.roll_sigma_deg, 4);
  v.f32("pitch sigma", m.pitch_sigma_deg, 4);
  v.f32("azimuth sigma", m.azimuth_sigma_deg, 4);
  v.hex32("extended solution status", m.ext_sol_status);
  v.u16("time since update", m.time_since_update_s);
  v.u16("reserved1", m.reserved1);
  v.hex32("reserved2", m.reserved2);
  v.hex32("reserved3", m.reserved3);
}

template <class V>
void layout(V& v, Corrimus& m) {
  v.u32("#IMU samples", m.imu_data_count);
  v.f64("pitch rate", m.pitch_rate, 9);
  v.f64("roll rate", m.roll_rate, 9);
  v.f64("yaw rate", m.yaw_rate, 9);
  v.f64("lateral acceleration", m.lateral_acc, 9);
  v.f64("longitudinal acceleration", m.longitudinal_acc, 9);
  v.f64("vertical acceleration", m.vertical_acc, 9);
  v.u32("reserved1", m.reserved1);
  v.u32("reserved2", m.reserved2);
}

template <class V>
void layout(V& v, Heading2& m) {
  v.enumeration("solution status", m.sol_status, kSolStatus);
  v.enumeration("position type", m.pos_type, kPosType);
  v.f32("length", m.length_m, 4);
  v.f32("heading", m.heading_deg, 4);
  v.f32("pitch", m.pitch_deg, 4);
  v.f32("reserved", m.reserved, 4);
  v.f32("heading sigma", m.heading_sigma_deg, 4);
  v.f32("pitch sigma", m.pitch_sigma_deg, 4);
  v.chars("rover id", m.rover_id);
  v.chars("master id", m.master_id);
  v.u8("#SVs", m.svs);
  v.u8("#solution SVs", m.soln_svs);
  v.u8("#obs", m.obs);
  v.u8("#multi", m.multi);
  v.hex8("solution source", m.sol_source);
  v.hex8("extended solution status", m.ext_sol_status);
  v.hex8("Galileo/BeiDou mask", m.galileo_beidou_mask);
  v.hex8("GPS/GLONASS mask", m.gps_glonass_mask);
}

template <class V>
void layout(V& v, Time& m) {
  v.enumeration("clock status", m.clock_status, kClockStatus);
  v.f64("offset", m.offset_s, 9);
  v.f64("offset sigma", m.offset_sigma_s, 9);
  v.f64("UTC offset", m.utc_offset_s, 9);
  v.u32("UTC year", m.utc_year);
  v.u8("UTC month", m.utc_month);
  v.u8("UTC day", m.utc_day);
  v.u8("UTC hour", m.utc_hour);
  v.u8("UTC minute", m.utc_minute);
  v.u32("UTC ms", m.utc_ms);
  v.enumeration("UTC status", m.utc_status, kUtcStatus);
}

}  // namespace zeus::gnss::oem7::detail
