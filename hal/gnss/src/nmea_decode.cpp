#include <algorithm>
#include <cctype>

#include "nmea_fields.hpp"
#include "zeus/gnss/nmea.hpp"

namespace zeus::gnss::nmea {
namespace {

using detail::Fields;

Gga decode_gga(const Fields& f) {
  Gga m;
  m.utc = f.utc(0);
  m.lat_deg = f.angle(1, 2, true);
  m.lon_deg = f.angle(3, 4, false);
  m.quality = f.integer(5, "quality", 0);
  if (m.quality > 9) f.fail(5, "quality", "is not 0..9");
  m.satellites = f.integer(6, "satellites", -1);
  m.hdop = f.number(7, "HDOP");
  m.alt_msl_m = f.number(8, "altitude");
  m.geoid_sep_m = f.number(10, "geoid separation");
  m.diff_age_s = f.number(12, "differential age");
  m.station = f.text(13);
  return m;
}

Rmc decode_rmc(const Fields& f) {
  Rmc m;
  m.utc = f.utc(0);
  m.active = f.letter(1, "status", "AV") == 'A';
  m.lat_deg = f.angle(2, 3, true);
  m.lon_deg = f.angle(4, 5, false);
  m.speed_knots = f.number(6, "speed");
  m.course_deg = f.number(7, "course");
  m.date = f.date_ddmmyy(8);
  m.magvar_deg = f.number(9, "magnetic variation");
  // Some receivers leave out the variation's E/W: "...,181207,0,A*75" ends with the mode.
  const bool mode_in_variation_field =
      f.size() == 11 && f.raw(10).size() == 1 &&
      std::string_view("ADFMNPRS").find(f.raw(10)[0]) != std::string_view::npos;
  if (mode_in_variation_field) {
    m.mode = f.letter(10, "mode", "ADEFMNPRS");
    return m;
  }
  if (f.letter(10, "variation E/W", "EW") == 'W') m.magvar_deg = -m.magvar_deg;
  m.mode = f.letter(11, "mode", "ADEFMNPRS");
  return m;
}

Vtg decode_vtg(const Fields& f) {
  Vtg m;
  m.course_true_deg = f.number(0, "course true");
  if (f.raw(1) == "T" || f.empty(1)) {
    m.course_magnetic_deg = f.number(2, "course magnetic");
    m.speed_knots = f.number(4, "speed knots");
    m.speed_kmh = f.number(6, "speed km/h");
    m.mode = f.letter(8, "mode", "ADEFMNPRS");
  } else {  // NMEA 1.x: course T, course M, knots, km/h without unit letters
    m.course_magnetic_deg = f.number(1, "course magnetic");
    m.speed_knots = f.number(2, "speed knots");
    m.speed_kmh = f.number(3, "speed km/h");
  }
  return m;
}

Gst decode_gst(const Fields& f) {
  Gst m;
  m.utc = f.utc(0);
  m.rms_m = f.number(1, "rms");
  m.major_m = f.number(2, "semi-major");
  m.minor_m = f.number(3, "semi-minor");
  m.orientation_deg = f.number(4, "orientation");
  m.lat_sigma_m = f.number(5, "latitude sigma");
  m.lon_sigma_m = f.number(6, "longitude sigma");
  m.alt_sigma_m = f.number(7, "altitude sigma");
  return m;
}

Gsa decode_gsa(const Fields& f) {
  Gsa m;
  m.selection = f.letter(0, "selection", "AM");
  m.fix_mode = f.integer(1, "fix mode", 0);
  if (m.fix_mode > 3) f.fail(1, "fix mode", "is not 1..3");
  for (std::size_t i = 2; i < 14; ++i) {
    const int prn = f.integer(i, "PRN", 0);
    if (prn > 0) m.prns.push_back(prn);
  }
  m.pdop = f.number(14, "PDOP");
  m.hdop = f.number(15, "HDOP");
  m.vdop = f.number(16, "VDOP");
  // NMEA 4.11 puts the system id here; some receivers a fourth DOP ("...,2.1,1.1,1.8,1.2").
  if (f.raw(17).find('.') == std::string_view::npos) {
    m.system_id = f.integer(17, "system id", -1);
  } else {
    (void)f.number(17, "fourth DOP");
  }
  return m;
}

Gsv decode_gsv(const Fields& f) {
  Gsv m;
  m.total_messages = f.integer(0, "message count", 0);
  m.message_number = f.integer(1, "message number", 0);
  m.satellites_in_view = f.integer(2, "satellites in view", 0);
  std::size_t i = 3;
  for (; i + 4 <= f.size(); i += 4) {
    Satellite s;
    s.prn = f.integer(i, "PRN", 0);
    s.elevation_deg = f.integer(i + 1, "elevation", -1);
    s.azimuth_deg = f.integer(i + 2, "azimuth", -1);
    s.snr_dbhz = f.integer(i + 3, "SNR", -1);
    m.satellites.push_back(s);
  }
  if (i < f.size() && !f.empty(i)) {
    // NMEA 4.1 signal id is one hex digit.
    const char c = f.raw(i)[0];
    if (f.raw(i).size() != 1 || !std::isxdigit(static_cast<unsigned char>(c))) {
      f.fail(i, "signal id", "is not a hex digit");
    }
    m.signal_id = std::isdigit(static_cast<unsigned char>(c)) ? c - '0' : (c | 0x20) - 'a' + 10;
  }
  return m;
}

Zda decode_zda(const Fields& f) {
  Zda m;
  m.utc = f.utc(0);
  const int day = f.integer(1, "day", 0);
  const int month = f.integer(2, "month", 0);
  const int year = f.integer(3, "year", 0);
  if (!f.empty(1) || !f.empty(2) || !f.empty(3)) {
    if (day < 1 || day > 31) f.fail(1, "day", "is not 1..31");
    if (month < 1 || month > 12) f.fail(2, "month", "is not 1..12");
    if (year < 1980 || year > 9999) f.fail(3, "year", "is not 1980..9999");
    m.date = Date{year, static_cast<unsigned>(month), static_cast<unsigned>(day)};
  }
  m.zone_hours = f.signed_integer(4, "zone hours", 0);  // "-05": five hours west
  m.zone_minutes = f.signed_integer(5, "zone minutes", 0);
  if (m.zone_hours < -13 || m.zone_hours > 13) f.fail(4, "zone hours", "is not -13..13");
  if (m.zone_minutes < -59 || m.zone_minutes > 59) f.fail(5, "zone minutes", "is not -59..59");
  return m;
}

Gns decode_gns(const Fields& f) {
  Gns m;
  m.utc = f.utc(0);
  m.lat_deg = f.angle(1, 2, true);
  m.lon_deg = f.angle(3, 4, false);
  m.mode = f.text(5);
  if (m.mode.find_first_not_of("NADPRFEMS") != std::string::npos) {
    f.fail(5, "mode", "has letters outside NADPRFEMS");
  }
  m.satellites = f.integer(6, "satellites", -1);
  m.hdop = f.number(7, "HDOP");
  m.alt_msl_m = f.number(8, "altitude");
  m.geoid_sep_m = f.number(9, "geoid separation");
  m.diff_age_s = f.number(10, "differential age");
  m.station = f.text(11);
  m.nav_status = f.letter(12, "navigation status", "SCUV");
  return m;
}

Gll decode_gll(const Fields& f) {
  Gll m;
  m.lat_deg = f.angle(0, 1, true);
  m.lon_deg = f.angle(2, 3, false);
  m.utc = f.utc(4);
  m.active = f.letter(5, "status", "AV") == 'A';
  m.mode = f.letter(6, "mode", "ADEFMNPRS");
  return m;
}

}  // namespace

std::string_view type_name(const Body& body) {
  static constexpr std::string_view kNames[] = {"GGA", "RMC", "VTG", "GST", "GSA",
                                                "GSV", "HDT", "ZDA", "GNS", "GLL"};
  return kNames[body.index()];
}

DecodeResult decode(std::string_view text) {
  DecodeResult result;
  if (text.size() < 7 || (text[0] != '$' && text[0] != '!')) {
    result.status = DecodeStatus::kError;
    result.error.message = "not an NMEA sentence";
    return result;
  }
  const auto star = text.rfind('*');
  const auto body = text.substr(1, (star == std::string_view::npos ? text.size() : star) - 1);
  std::vector<std::string_view> fields;
  std::size_t pos = 0;
  const auto first_comma = body.find(',');
  const auto address = body.substr(0, first_comma);
  if (address.size() != 5 || address[0] == 'P') return result;  // proprietary or odd: skip
  pos = first_comma == std::string_view::npos ? body.size() : first_comma + 1;
  while (first_comma != std::string_view::npos) {
    const auto comma = body.find(',', pos);
    fields.push_back(body.substr(pos, comma == std::string_view::npos ? body.npos : comma - pos));
    if (comma == std::string_view::npos) break;
    pos = comma + 1;
  }
  const auto type = address.substr(2);
  result.sentence.talker = std::string(address.substr(0, 2));
  const Fields f(address, std::move(fields));
  try {
    if (type == "GGA")
      result.sentence.body = decode_gga(f);
    else if (type == "RMC")
      result.sentence.body = decode_rmc(f);
    else if (type == "VTG")
      result.sentence.body = decode_vtg(f);
    else if (type == "GST")
      result.sentence.body = decode_gst(f);
    else if (type == "GSA")
      result.sentence.body = decode_gsa(f);
    else if (type == "GSV")
      result.sentence.body = decode_gsv(f);
    else if (type == "HDT")
      result.sentence.body = Hdt{f.number(0, "heading")};
    else if (type == "ZDA")
      result.sentence.body = decode_zda(f);
    else if (type == "GNS")
      result.sentence.body = decode_gns(f);
    else if (type == "GLL")
      result.sentence.body = decode_gll(f);
    else
      return result;
  } catch (const detail::FieldError& e) {
    result.status = DecodeStatus::kError;
    result.error.message = e.what();
    return result;
  }
  result.status = DecodeStatus::kDecoded;
  return result;
}

}  // namespace zeus::gnss::nmea
