// The wire side of nmea.hpp: same field order as the decoder, written once per type.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "zeus/gnss/framer.hpp"
#include "zeus/gnss/nmea.hpp"

namespace zeus::gnss::nmea {
namespace {

class Writer {
 public:
  explicit Writer(std::string address) { out_ = "$" + address; }
  Writer& empty() {
    out_ += ',';
    return *this;
  }
  Writer& text(std::string_view s) {
    out_ += ',';
    out_ += s;
    return *this;
  }
  Writer& letter(char c) {
    out_ += ',';
    if (c != 0) out_ += c;
    return *this;
  }
  Writer& number(double v, int decimals) {
    out_ += ',';
    if (std::isfinite(v)) append_fixed(v, decimals);
    return *this;
  }
  Writer& integer(int v, int width = 0) {
    out_ += ',';
    if (v >= 0) {
      char buf[16];
      std::snprintf(buf, sizeof buf, "%0*d", width, v);
      out_ += buf;
    }
    return *this;
  }
  Writer& utc(Utc t) {
    out_ += ',';
    if (!t.valid()) return *this;
    // Round to centiseconds first so 59.999 s never prints as "60.00".
    const std::int64_t cs = (t.time_of_day_ns + 5'000'000) / 10'000'000;
    char buf[16];
    std::snprintf(buf, sizeof buf, "%02d%02d%02d.%02d", static_cast<int>(cs / 360000 % 24),
                  static_cast<int>(cs / 6000 % 60), static_cast<int>(cs / 100 % 60),
                  static_cast<int>(cs % 100));
    out_ += buf;
    return *this;
  }
  // ddmm.mmmmmmm,N (7 decimals of minutes = 0.2 mm) or empty fields.
  Writer& angle(double deg, bool latitude) {
    if (!std::isfinite(deg)) return empty().empty();
    const double a = std::fabs(deg);
    // Work in 1e-7 minutes so rounding never leaves "60.0000000" minutes.
    const auto units = static_cast<std::int64_t>(std::llround(a * 60.0 * 1e7));
    const std::int64_t whole_deg = units / (60LL * 10'000'000);
    const std::int64_t rem = units % (60LL * 10'000'000);
    char buf[32];
    std::snprintf(buf, sizeof buf, latitude ? ",%02lld%02lld.%07lld" : ",%03lld%02lld.%07lld",
                  static_cast<long long>(whole_deg), static_cast<long long>(rem / 10'000'000),
                  static_cast<long long>(rem % 10'000'000));
    out_ += buf;
    out_ += ',';
    out_ += latitude ? (deg < 0 ? 'S' : 'N') : (deg < 0 ? 'W' : 'E');
    return *this;
  }
  Writer& date(Date d) {
    out_ += ',';
    if (!d.valid()) return *this;
    char buf[16];
    std::snprintf(buf, sizeof buf, "%02u%02u%02d", d.day, d.month, d.year % 100);
    out_ += buf;
    return *this;
  }
  std::string finish() {
    char buf[8];
    std::snprintf(buf, sizeof buf, "*%02X\r\n", nmea_checksum(std::string_view(out_).substr(1)));
    return out_ + buf;
  }

 private:
  // Room for any finite double in fixed notation (309 integer digits); a value that still does
  // not fit (or is not finite) becomes an empty field, never garbage (found by fuzz_nmea).
  void append_fixed(double v, int decimals) {
    char buf[400];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
    if (r.ec == std::errc{}) out_.append(buf, r.ptr);
  }
  std::string out_;
};

struct Encode {
  const std::string& talker;
  Writer w(std::string_view type) const { return Writer(talker + std::string(type)); }

  std::string operator()(const Gga& m) const {
    auto x = w("GGA");
    x.utc(m.utc).angle(m.lat_deg, true).angle(m.lon_deg, false).integer(m.quality);
    x.integer(m.satellites, 2).number(m.hdop, 2).number(m.alt_msl_m, 3).text("M");
    x.number(m.geoid_sep_m, 3).text("M").number(m.diff_age_s, 1).text(m.station);
    return x.finish();
  }
  std::string operator()(const Rmc& m) const {
    auto x = w("RMC");
    x.utc(m.utc).letter(m.active ? 'A' : 'V').angle(m.lat_deg, true).angle(m.lon_deg, false);
    x.number(m.speed_knots, 3).number(m.course_deg, 2).date(m.date);
    x.number(std::fabs(m.magvar_deg), 1);
    x.letter(std::isfinite(m.magvar_deg) ? (m.magvar_deg < 0 ? 'W' : 'E') : 0).letter(m.mode);
    return x.finish();
  }
  std::string operator()(const Vtg& m) const {
    auto x = w("VTG");
    x.number(m.course_true_deg, 2).text("T").number(m.course_magnetic_deg, 2).text("M");
    x.number(m.speed_knots, 3).text("N").number(m.speed_kmh, 3).text("K").letter(m.mode);
    return x.finish();
  }
  std::string operator()(const Gst& m) const {
    auto x = w("GST");
    x.utc(m.utc).number(m.rms_m, 3).number(m.major_m, 3).number(m.minor_m, 3);
    x.number(m.orientation_deg, 1).number(m.lat_sigma_m, 3).number(m.lon_sigma_m, 3);
    x.number(m.alt_sigma_m, 3);
    return x.finish();
  }
  std::string operator()(const Gsa& m) const {
    auto x = w("GSA");
    x.letter(m.selection).integer(m.fix_mode > 0 ? m.fix_mode : -1);
    for (std::size_t i = 0; i < 12; ++i) x.integer(i < m.prns.size() ? m.prns[i] : -1, 2);
    x.number(m.pdop, 2).number(m.hdop, 2).number(m.vdop, 2);
    if (m.system_id >= 0) x.integer(m.system_id);
    return x.finish();
  }
  std::string operator()(const Gsv& m) const {
    auto x = w("GSV");
    x.integer(m.total_messages).integer(m.message_number).integer(m.satellites_in_view, 2);
    for (const auto& s : m.satellites) {
      x.integer(s.prn, 2)
          .integer(s.elevation_deg, 2)
          .integer(s.azimuth_deg, 3)
          .integer(s.snr_dbhz, 2);
    }
    if (m.signal_id >= 0) {
      const char digits[] = "0123456789ABCDEF";
      x.letter(digits[m.signal_id & 0xF]);
    }
    return x.finish();
  }
  std::string operator()(const Hdt& m) const {
    auto x = w("HDT");
    x.number(m.heading_deg, 3).text("T");
    return x.finish();
  }
  std::string operator()(const Zda& m) const {
    auto x = w("ZDA");
    x.utc(m.utc);
    if (m.date.valid()) {
      x.integer(static_cast<int>(m.date.day), 2).integer(static_cast<int>(m.date.month), 2);
      x.integer(m.date.year, 4);
    } else {
      x.empty().empty().empty();
    }
    x.integer(m.zone_hours, 2).integer(m.zone_minutes, 2);
    return x.finish();
  }
  std::string operator()(const Gns& m) const {
    auto x = w("GNS");
    x.utc(m.utc).angle(m.lat_deg, true).angle(m.lon_deg, false).text(m.mode);
    x.integer(m.satellites, 2).number(m.hdop, 2).number(m.alt_msl_m, 3);
    x.number(m.geoid_sep_m, 3).number(m.diff_age_s, 1).text(m.station);
    if (m.nav_status != 0) x.letter(m.nav_status);
    return x.finish();
  }
  std::string operator()(const Gll& m) const {
    auto x = w("GLL");
    x.angle(m.lat_deg, true).angle(m.lon_deg, false).utc(m.utc).letter(m.active ? 'A' : 'V');
    x.letter(m.mode);
    return x.finish();
  }
};

}  // namespace

std::string encode(const Sentence& sentence) {
  return std::visit(Encode{sentence.talker}, sentence.body);
}

}  // namespace zeus::gnss::nmea
