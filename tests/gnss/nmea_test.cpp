// NMEA sentences: decoding real receiver text, encoder/decoder round trips for every type and
// talker, errors that name the field, and the framer's resync after damage.
#include "zeus/gnss/nmea.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "zeus/gnss/decoder.hpp"
#include "zeus/gnss/framer.hpp"

namespace zeus::gnss {
namespace {

std::vector<std::string> frame_all(const std::string& bytes, FramerStats* stats = nullptr) {
  Framer framer;
  std::vector<std::string> out;
  framer.feed({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()},
              [&](const Frame& f) { out.emplace_back(f.text()); });
  framer.finish();
  if (stats) *stats = framer.stats();
  return out;
}

std::string with_checksum(const std::string& body) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "*%02X", nmea_checksum(body));
  return "$" + body + buf;
}

TEST(Nmea, DecodesARealGgaFromAUbloxNeoM8n) {
  const auto r =
      nmea::decode("$GNGGA,171926.00,4404.14063,N,12118.85478,W,1,12,0.91,1147.2,M,-21.3,M,,*44");
  ASSERT_EQ(r.status, nmea::DecodeStatus::kDecoded) << r.error.message;
  EXPECT_EQ(r.sentence.talker, "GN");
  const auto& g = std::get<nmea::Gga>(r.sentence.body);
  EXPECT_EQ(g.utc.time_of_day_ns, (17 * 3600 + 19 * 60 + 26) * 1'000'000'000LL);
  EXPECT_NEAR(g.lat_deg, 44.0 + 4.14063 / 60.0, 1e-12);
  EXPECT_NEAR(g.lon_deg, -(121.0 + 18.85478 / 60.0), 1e-12);
  EXPECT_EQ(g.quality, 1);
  EXPECT_EQ(g.satellites, 12);
  EXPECT_DOUBLE_EQ(g.hdop, 0.91);
  EXPECT_DOUBLE_EQ(g.alt_msl_m, 1147.2);
  EXPECT_DOUBLE_EQ(g.geoid_sep_m, -21.3);
  EXPECT_TRUE(std::isnan(g.diff_age_s));
}

TEST(Nmea, BadFieldIsAnErrorNamingTypeFieldAndValue) {
  const auto r =
      nmea::decode(with_checksum("GPGGA,123519,4807.038,N,01131.000,E,1,x8,0.9,545.4,M,46.9,M,,"));
  ASSERT_EQ(r.status, nmea::DecodeStatus::kError);
  EXPECT_NE(r.error.message.find("GPGGA field 7 (satellites): 'x8'"), std::string::npos)
      << r.error.message;
  const auto lat =
      nmea::decode(with_checksum("GPRMC,123519,A,4867.038,N,01131.000,E,0,0,230394,,"));
  ASSERT_EQ(lat.status, nmea::DecodeStatus::kError);
  EXPECT_NE(lat.error.message.find("latitude"), std::string::npos) << lat.error.message;
}

TEST(Nmea, ProprietaryAndUnknownTypesAreUnsupportedNotErrors) {
  EXPECT_EQ(nmea::decode(with_checksum("PUBX,00,103607.00")).status,
            nmea::DecodeStatus::kUnsupported);
  EXPECT_EQ(nmea::decode(with_checksum("GPTXT,01,01,02,ANTSTATUS=OK")).status,
            nmea::DecodeStatus::kUnsupported);
}

std::vector<nmea::Body> sample_bodies() {
  nmea::Gga gga;
  gga.utc = {(1 * 3600 + 2 * 60 + 3) * 1'000'000'000LL + 450'000'000};
  gga.lat_deg = -45.877567167;
  gga.lon_deg = 170.500111333;
  gga.quality = 4;
  gga.satellites = 17;
  gga.hdop = 0.62;
  gga.alt_msl_m = 14.2;
  gga.geoid_sep_m = 1.8;
  gga.diff_age_s = 1.0;
  gga.station = "0123";
  nmea::Rmc rmc;
  rmc.utc = gga.utc;
  rmc.active = true;
  rmc.lat_deg = 44.0690105;
  rmc.lon_deg = -121.314246333;
  rmc.speed_knots = 0.117;
  rmc.course_deg = 359.11;
  rmc.date = {2015, 3, 18};
  rmc.magvar_deg = -14.4;
  rmc.mode = 'A';
  nmea::Vtg vtg;
  vtg.course_true_deg = 12.5;
  vtg.course_magnetic_deg = 26.9;
  vtg.speed_knots = 3.2;
  vtg.speed_kmh = 5.926;
  vtg.mode = 'D';
  nmea::Gst gst;
  gst.utc = gga.utc;
  gst.rms_m = 0.6;
  gst.major_m = 0.038;
  gst.minor_m = 0.021;
  gst.orientation_deg = 89.5;
  gst.lat_sigma_m = 0.022;
  gst.lon_sigma_m = 0.037;
  gst.alt_sigma_m = 0.058;
  nmea::Gsa gsa;
  gsa.selection = 'A';
  gsa.fix_mode = 3;
  gsa.prns = {1, 11, 31, 14};
  gsa.pdop = 1.56;
  gsa.hdop = 0.91;
  gsa.vdop = 1.27;
  gsa.system_id = 1;
  nmea::Gsv gsv;
  gsv.total_messages = 3;
  gsv.message_number = 1;
  gsv.satellites_in_view = 10;
  gsv.satellites = {{66, 37, 78, 27}, {67, 62, 349, -1}, {68, 20, 296, 25}};
  gsv.signal_id = 1;
  nmea::Zda zda;
  zda.utc = gga.utc;
  zda.date = {2021, 3, 6};
  nmea::Gns gns;
  gns.utc = gga.utc;
  gns.lat_deg = 53.450657;
  gns.lon_deg = -2.240411;
  gns.mode = "AANN";
  gns.satellites = 6;
  gns.hdop = 5.88;
  gns.alt_msl_m = 56.0;
  gns.geoid_sep_m = 48.5;
  gns.nav_status = 'V';
  nmea::Gll gll;
  gll.lat_deg = 53.45067;
  gll.lon_deg = -2.240427;
  gll.utc = gga.utc;
  gll.active = true;
  gll.mode = 'A';
  return {gga, rmc, vtg, gst, gsa, gsv, nmea::Hdt{274.07}, zda, gns, gll};
}

bool near(double a, double b, double tol) {
  return (std::isnan(a) && std::isnan(b)) || std::fabs(a - b) <= tol;
}

// Compares what the encoder writes with the precision it writes it.
void expect_same(const nmea::Body& want, const nmea::Body& got) {
  ASSERT_EQ(want.index(), got.index());
  std::visit(
      [&](const auto& w) {
        using T = std::decay_t<decltype(w)>;
        const auto& g = std::get<T>(got);
        constexpr double kAngle = 1e-9;  // 1e-7 minutes
        if constexpr (requires { w.utc; }) {
          EXPECT_NEAR(static_cast<double>(w.utc.time_of_day_ns),
                      static_cast<double>(g.utc.time_of_day_ns), 5e6);
        }
        if constexpr (requires { w.lat_deg; }) {
          EXPECT_TRUE(near(w.lat_deg, g.lat_deg, kAngle)) << w.lat_deg << " vs " << g.lat_deg;
          EXPECT_TRUE(near(w.lon_deg, g.lon_deg, kAngle)) << w.lon_deg << " vs " << g.lon_deg;
        }
        if constexpr (std::is_same_v<T, nmea::Gga>) {
          EXPECT_EQ(w.quality, g.quality);
          EXPECT_EQ(w.satellites, g.satellites);
          EXPECT_TRUE(near(w.alt_msl_m, g.alt_msl_m, 1e-3));
          EXPECT_TRUE(near(w.geoid_sep_m, g.geoid_sep_m, 1e-3));
          EXPECT_EQ(w.station, g.station);
        } else if constexpr (std::is_same_v<T, nmea::Rmc>) {
          EXPECT_EQ(w.active, g.active);
          EXPECT_EQ(w.date.year, g.date.year);
          EXPECT_EQ(w.date.month, g.date.month);
          EXPECT_EQ(w.date.day, g.date.day);
          EXPECT_TRUE(near(w.speed_knots, g.speed_knots, 1e-3));
          EXPECT_TRUE(near(w.course_deg, g.course_deg, 1e-2));
          EXPECT_TRUE(near(w.magvar_deg, g.magvar_deg, 0.1));
          EXPECT_EQ(w.mode, g.mode);
        } else if constexpr (std::is_same_v<T, nmea::Vtg>) {
          EXPECT_TRUE(near(w.course_true_deg, g.course_true_deg, 1e-2));
          EXPECT_TRUE(near(w.speed_kmh, g.speed_kmh, 1e-3));
          EXPECT_EQ(w.mode, g.mode);
        } else if constexpr (std::is_same_v<T, nmea::Gst>) {
          EXPECT_TRUE(near(w.lat_sigma_m, g.lat_sigma_m, 1e-3));
          EXPECT_TRUE(near(w.alt_sigma_m, g.alt_sigma_m, 1e-3));
        } else if constexpr (std::is_same_v<T, nmea::Gsa>) {
          EXPECT_EQ(w.fix_mode, g.fix_mode);
          EXPECT_EQ(w.prns, g.prns);
          EXPECT_EQ(w.system_id, g.system_id);
          EXPECT_TRUE(near(w.vdop, g.vdop, 1e-2));
        } else if constexpr (std::is_same_v<T, nmea::Gsv>) {
          ASSERT_EQ(w.satellites.size(), g.satellites.size());
          for (std::size_t i = 0; i < w.satellites.size(); ++i) {
            EXPECT_EQ(w.satellites[i].prn, g.satellites[i].prn);
            EXPECT_EQ(w.satellites[i].snr_dbhz, g.satellites[i].snr_dbhz);
          }
          EXPECT_EQ(w.signal_id, g.signal_id);
        } else if constexpr (std::is_same_v<T, nmea::Hdt>) {
          EXPECT_TRUE(near(w.heading_deg, g.heading_deg, 1e-3));
        } else if constexpr (std::is_same_v<T, nmea::Zda>) {
          EXPECT_EQ(w.date.year, g.date.year);
          EXPECT_EQ(w.date.day, g.date.day);
        } else if constexpr (std::is_same_v<T, nmea::Gns>) {
          EXPECT_EQ(w.mode, g.mode);
          EXPECT_EQ(w.nav_status, g.nav_status);
        } else if constexpr (std::is_same_v<T, nmea::Gll>) {
          EXPECT_EQ(w.active, g.active);
        }
      },
      want);
}

TEST(Nmea, EveryTypeRoundTripsThroughEncoderFramerAndDecoderForEveryTalker) {
  for (const char* talker : {"GP", "GN", "GL", "GA", "GB", "BD", "GQ"}) {
    for (const auto& body : sample_bodies()) {
      SCOPED_TRACE(std::string(talker) + std::string(nmea::type_name(body)));
      const auto wire = nmea::encode({talker, body});
      ASSERT_EQ(wire.substr(wire.size() - 2), "\r\n");
      const auto frames = frame_all(wire);
      ASSERT_EQ(frames.size(), 1U) << wire;
      const auto r = nmea::decode(frames[0]);
      ASSERT_EQ(r.status, nmea::DecodeStatus::kDecoded) << r.error.message << " in " << wire;
      EXPECT_EQ(r.sentence.talker, talker);
      expect_same(body, r.sentence.body);
    }
  }
}

TEST(Nmea, EncoderNeverPrintsSixtyMinutesOrSixtySeconds) {
  nmea::Gga gga;
  gga.utc = {86'399'999'000'000};  // 23:59:59.999
  gga.lat_deg = 10.0 - 1e-12;      // rounds to 10 degrees 00.0000000
  gga.lon_deg = 0;
  gga.quality = 1;
  const auto wire = nmea::encode({"GP", gga});
  EXPECT_EQ(wire.find("60."), std::string::npos) << wire;
  EXPECT_EQ(nmea::decode(frame_all(wire).at(0)).status, nmea::DecodeStatus::kDecoded) << wire;
}

TEST(NmeaFramer, ResyncsAfterGarbageACutLineAndABadChecksum) {
  const std::string good1 = "$GPHDT,274.07,T*03";
  const std::string good2 = nmea::encode({"GN", nmea::Hdt{12.5}});
  std::string bad = good1;
  bad[8] = '8';  // checksum no longer matches
  const std::string input = "\x01\xff garbage $$ " + good1 + "\r\n" + "$GPGGA,1234,48" +  // cut
                            good2 + bad + "\r\n" + good1 + "\n";
  FramerStats stats;
  const auto frames = frame_all(input, &stats);
  ASSERT_EQ(frames.size(), 3U);
  EXPECT_EQ(frames[0], good1);
  EXPECT_EQ(frames[1] + "\r\n", good2);
  EXPECT_EQ(frames[2], good1);
  EXPECT_EQ(stats.error(FrameError::kNmeaTruncated), 1U);
  EXPECT_EQ(stats.error(FrameError::kNmeaChecksum), 1U);
}

TEST(NmeaFramer, ByteAtATimeFeedingFindsTheSameFrames) {
  std::string input;
  for (const auto& body : sample_bodies()) input += nmea::encode({"GP", body});
  Framer framer;
  std::size_t count = 0;
  for (const char c : input) {
    const auto b = static_cast<std::uint8_t>(c);
    framer.feed({&b, 1}, [&](const Frame&) { ++count; });
  }
  EXPECT_EQ(count, sample_bodies().size());
  EXPECT_EQ(framer.stats().error_total(), 0U);
}

TEST(NmeaFramer, OverlongLineIsRejectedAndFollowingSentenceKept) {
  const std::string good = nmea::encode({"GP", nmea::Hdt{1.0}});
  const std::string input = "$GPTXT," + std::string(2000, 'A') + good;
  FramerStats stats;
  const auto frames = frame_all(input, &stats);
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(stats.error(FrameError::kNmeaTooLong) + stats.error(FrameError::kNmeaTruncated), 1U);
}

TEST(GnssDecoder, RandomBytesNeverCrashAndAreCounted) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> byte(0, 255);
  GnssDecoder decoder;
  std::vector<std::uint8_t> noise(200'000);
  for (auto& b : noise) b = static_cast<std::uint8_t>(byte(rng));
  // Sprinkle sync bytes so every parser path runs.
  for (std::size_t i = 0; i < noise.size(); i += 97) noise[i] = "$#%\xaa"[i % 4];
  decoder.feed(noise, 1, {});
  decoder.finish();
  EXPECT_GT(decoder.stats().framer.skipped_bytes, 0U);
  // And a valid sentence right after still comes through.
  const auto good = nmea::encode({"GP", nmea::Hdt{90.0}});
  int headings = 0;
  decoder.feed({reinterpret_cast<const std::uint8_t*>(good.data()), good.size()}, 2,
               [&](const GnssSample& s) { headings += std::holds_alternative<GnssHeading>(s); });
  EXPECT_EQ(headings, 1);
}

// A checksum-valid ZDA from the year 9018 once overflowed UTC nanoseconds (found by fuzz_nmea
// under UBSan): dates beyond int64 nanoseconds are ignored; a sane ZDA still gives the time.
TEST(GnssDecoder, ZdaYearBeyondInt64NanosecondsIsIgnoredNotOverflowed) {
  GnssDecoder decoder;
  int times = 0;
  std::int64_t utc_ns = 0;
  const auto count = [&](const GnssSample& s) {
    if (const auto* t = std::get_if<GnssTime>(&s)) {
      ++times;
      utc_ns = t->utc_ns;
    }
  };
  for (const std::string body :
       {"GPZDA,120000.00,01,01,9018,00,00", "GPZDA,120000.00,14,12,2026,00,00"}) {
    const std::string line = with_checksum(body) + "\r\n";
    decoder.feed({reinterpret_cast<const std::uint8_t*>(line.data()), line.size()}, 1, count);
  }
  EXPECT_EQ(times, 1);
  EXPECT_EQ(utc_ns, 1'797'249'600'000'000'000);  // 2026-12-14T12:00:00Z
}

std::vector<GnssSample> assemble(const std::vector<std::string>& sentences) {
  std::string bytes;
  for (const std::string& s : sentences) bytes += with_checksum(s) + "\r\n";
  GnssDecoder decoder;
  std::vector<GnssSample> out;
  const auto sink = [&](const GnssSample& s) { out.push_back(s); };
  decoder.feed({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, 1, sink);
  decoder.finish(sink);
  return out;
}

template <class T>
std::vector<T> only(const std::vector<GnssSample>& samples) {
  std::vector<T> out;
  for (const GnssSample& s : samples) {
    if (const auto* t = std::get_if<T>(&s)) out.push_back(*t);
  }
  return out;
}

TEST(NmeaAssembler, SlowerRmcAfterThePublishedGgaStillGivesSpeedAndCourse) {
  // 10 Hz GGA, 1 Hz RMC: the epoch's end is learnt as GGA, the RMC comes after it.
  std::vector<std::string> s;
  for (int i = 0; i < 3; ++i) {
    const std::string t = "1235" + std::to_string(10 + i) + ".00";
    s.push_back("GPGGA," + t + ",4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,");
    if (i == 2) s.push_back("GPRMC," + t + ",A,4807.038,N,01131.000,E,022.4,084.4,230394,,,A");
  }
  const auto samples = assemble(s);
  EXPECT_EQ(only<GnssFix>(samples).size(), 3U);
  const auto velocities = only<GnssVelocity>(samples);
  ASSERT_EQ(velocities.size(), 1U);
  EXPECT_NEAR(velocities[0].speed_mps, 22.4 * 1852.0 / 3600.0, 1e-9);
  EXPECT_NEAR(velocities[0].course_rad, 84.4 * std::numbers::pi / 180.0, 1e-12);
}

TEST(NmeaAssembler, SimulatorModeIsNeverAFix) {
  const auto samples = assemble({
      "GPGGA,123519,4807.038,N,01131.000,E,8,08,0.9,545.4,M,46.9,M,,",
      "GPRMC,123519,V,4807.038,N,01131.000,E,022.4,084.4,230394,,,S",
      "GPGGA,123520,4807.038,N,01131.000,E,8,08,0.9,545.4,M,46.9,M,,",
      "GPGLL,4807.038,N,01131.000,E,123520,V,S",
      "GPGGA,123521,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",
      "GPRMC,123521,A,4807.038,N,01131.000,E,022.4,084.4,230394,,,S",
  });
  const auto fixes = only<GnssFix>(samples);
  ASSERT_EQ(fixes.size(), 3U);
  for (const GnssFix& f : fixes) {
    EXPECT_EQ(f.type, FixType::kNone);
    EXPECT_LT(f.dimension, 2);
  }
}

TEST(NmeaAssembler, GllAloneIsNoFixAndTheLastEpochIsPublished) {
  const auto gll_only = assemble(
      {"GPGLL,4807.038,N,01131.000,E,123519,A,A", "GPGLL,4807.038,N,01131.000,E,123520,A,A"});
  EXPECT_TRUE(only<GnssFix>(gll_only).empty());
  const auto last = assemble({"GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"});
  const auto fixes = only<GnssFix>(last);
  ASSERT_EQ(fixes.size(), 1U);
  EXPECT_EQ(fixes[0].dimension, 3);
  EXPECT_EQ(fixes[0].type, FixType::kAutonomous);
}

TEST(Nmea, ValidVariantsAreDecoded) {
  const auto rmc =
      nmea::decode(with_checksum("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,181207,0,A"));
  ASSERT_EQ(rmc.status, nmea::DecodeStatus::kDecoded) << rmc.error.message;
  EXPECT_EQ(std::get<nmea::Rmc>(rmc.sentence.body).mode, 'A');
  EXPECT_DOUBLE_EQ(std::get<nmea::Rmc>(rmc.sentence.body).magvar_deg, 0.0);
  const auto zda = nmea::decode("$INZDA,194104,16,09,2006,-05,00*73");
  ASSERT_EQ(zda.status, nmea::DecodeStatus::kDecoded) << zda.error.message;
  EXPECT_EQ(std::get<nmea::Zda>(zda.sentence.body).zone_hours, -5);
  const auto gsa = nmea::decode(with_checksum("GNGSA,A,3,04,05,,09,12,,,24,,,,,2.1,1.1,1.8,1.2"));
  ASSERT_EQ(gsa.status, nmea::DecodeStatus::kDecoded) << gsa.error.message;
  EXPECT_DOUBLE_EQ(std::get<nmea::Gsa>(gsa.sentence.body).vdop, 1.8);
  EXPECT_EQ(std::get<nmea::Gsa>(gsa.sentence.body).system_id, -1);
  // Still errors: a zone beyond 13 hours, an RMC whose last field is no mode.
  EXPECT_EQ(nmea::decode(with_checksum("INZDA,194104,16,09,2006,-15,00")).status,
            nmea::DecodeStatus::kError);
  EXPECT_EQ(
      nmea::decode(with_checksum("GPRMC,123519,A,4807.038,N,01131.000,E,1,2,181207,0,X")).status,
      nmea::DecodeStatus::kError);
}

}  // namespace
}  // namespace zeus::gnss
