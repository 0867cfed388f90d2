// OEM7: CRC against a real receiver's ASCII log, every supported log round-tripped through
// binary, short binary, ASCII and short ASCII, errors naming the field, sample conversion.
#include "zeus/gnss/oem7.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "zeus/gnss/decoder.hpp"
#include "zeus/gnss/framer.hpp"
#include "zeus/gnss/oem7_converter.hpp"

namespace zeus::gnss {
namespace {

std::vector<oem7::DecodeResult> decode_wire(std::span<const std::uint8_t> wire,
                                            FramerStats* stats = nullptr) {
  Framer framer;
  std::vector<oem7::DecodeResult> out;
  framer.feed(wire, [&](const Frame& f) { out.push_back(oem7::decode(f)); });
  if (stats) *stats = framer.stats();
  return out;
}

std::vector<oem7::DecodeResult> decode_wire(const std::string& s, FramerStats* stats = nullptr) {
  return decode_wire({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}, stats);
}

TEST(Oem7, CrcMatchesALogWrittenByAnOem7Receiver) {
  // From novatel_edie's BESTUTMBIN.GPS capture (an OEM7500's own ASCII output).
  const std::string log =
      "#BESTUTMA,USB1,0,73.0,FINESTEERING,2237,270605.000,1a000000,a40a,17007;SOL_COMPUTED,WAAS,"
      "11,U,5670746.0187,707662.0088,1098.7489,-17.0000,WGS84,0.8816,0.6843,1.9549,\"131\",4.000,"
      "0.000,30,9,9,9,0,06,00,03*16afb629\r\n";
  FramerStats stats;
  const auto frames = decode_wire(log, &stats);
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(stats.frame(FrameKind::kOem7Ascii), 1U);
  std::string damaged = log;
  damaged[60] = '9';
  decode_wire(damaged, &stats);
  EXPECT_EQ(stats.error(FrameError::kOem7AsciiCrc), 1U);
}

oem7::Message message_with(oem7::Body body) {
  oem7::Message m;
  m.header.week = 2237;
  m.header.ms = 270605250;
  m.header.sequence = 7;
  m.header.idle_time = 146;
  m.header.receiver_status = 0x1a000000;
  m.header.sw_version = 17007;
  m.body = std::move(body);
  return m;
}

std::vector<oem7::Body> sample_bodies() {
  oem7::BestPos pos;
  pos.pos_type = 50;
  pos.lat_deg = 51.11636418888;
  pos.lon_deg = -114.03832502118;
  pos.height_msl_m = 1064.952;
  pos.undulation_m = -16.2712F;
  pos.lat_sigma_m = 1.6961F;
  pos.lon_sigma_m = 1.3636F;
  pos.height_sigma_m = 3.6449F;
  pos.station = {'1', '3', '1', 0};
  pos.diff_age_s = 4.0F;
  pos.svs = 30;
  pos.soln_svs = 9;
  pos.ext_sol_status = 6;
  pos.gps_glonass_mask = 3;
  oem7::BestVel vel;
  vel.latency_s = 0.25F;
  vel.horizontal_speed_mps = 12.375;
  vel.track_ground_deg = 271.25;
  vel.vertical_speed_mps = -0.125;
  oem7::Psrdop2 dop;
  dop.gdop = 1.5F;
  dop.pdop = 1.25F;
  dop.hdop = 0.75F;
  dop.vdop = 1.0F;
  dop.systems = {{0, 0.5F}, {2, 0.625F}, {3, 0.75F}};
  oem7::Inspvax x;
  x.lat_deg = 51.15043818738801;
  x.lon_deg = -114.03067390113745;
  x.height_msl_m = 1096.5;
  x.undulation_m = -16.75F;
  x.north_mps = 1.5;
  x.east_mps = -2.25;
  x.up_mps = 0.125;
  x.roll_deg = -1.426204;
  x.pitch_deg = -1.129982;
  x.azimuth_deg = 90.001353;
  x.lat_sigma_m = 0.02F;
  x.azimuth_sigma_deg = 0.05F;
  x.ext_sol_status = 0x00000002;
  x.time_since_update_s = 3;
  oem7::Inspva pva;
  pva.week = 2101;
  pva.seconds = 148472.9;
  pva.lat_deg = 51.150438;
  pva.lon_deg = -114.030673;
  pva.height_hae_m = 1079.875;
  pva.roll_deg = -0.871901955;
  pva.pitch_deg = -0.65018;
  pva.azimuth_deg = 338.128279128;
  pva.ins_status = 7;
  oem7::Insstdev sd;
  sd.lat_sigma_m = 2.2995F;
  sd.azimuth_sigma_deg = 14.4096F;
  sd.ext_sol_status = 318767109;
  oem7::Corrimus imu;
  imu.imu_data_count = 125;
  imu.pitch_rate = -3.85303078665541e-05;
  imu.yaw_rate = -0.0005243785097165584;
  imu.vertical_acc = 0.0008810227327633436;
  oem7::Heading2 h2;
  h2.length_m = 1.5F;
  h2.heading_deg = 123.25F;
  h2.pitch_deg = -0.5F;
  h2.heading_sigma_deg = 0.125F;
  h2.rover_id = {'R', 'O', 'V', 'R'};
  h2.soln_svs = 12;
  oem7::Time t;
  t.offset_s = 1.2e-8;
  t.utc_offset_s = -18.0;
  t.utc_year = 2026;
  t.utc_month = 12;
  t.utc_day = 13;
  t.utc_hour = 22;
  t.utc_minute = 41;
  t.utc_ms = 59'250;
  return {pos, vel, dop, x, pva, sd, imu, h2, t};
}

template <class T>
void expect_fields_equal(const T& a, const T& b, bool ascii);

// Field-wise comparison by re-encoding: equal binary bodies mean equal fields. For ASCII the
// printed precision applies, so compare the ASCII renderings instead (both directions run).
void expect_same(const oem7::Message& want, const oem7::Message& got, bool ascii) {
  ASSERT_EQ(want.body.index(), got.body.index());
  if (ascii) {
    EXPECT_EQ(oem7::encode_short_ascii(want), oem7::encode_short_ascii(got));
  } else {
    EXPECT_EQ(oem7::encode_short_binary(want), oem7::encode_short_binary(got));
  }
  EXPECT_EQ(want.header.week, got.header.week);
  EXPECT_EQ(want.header.ms, got.header.ms);
}

TEST(Oem7, EveryLogRoundTripsInAllFourWireForms) {
  for (const auto& body : sample_bodies()) {
    const auto m = message_with(body);
    SCOPED_TRACE(std::string(oem7::message_name(oem7::message_id(body))));
    {
      const auto r = decode_wire(oem7::encode_binary(m));
      ASSERT_EQ(r.size(), 1U);
      ASSERT_EQ(r[0].status, oem7::DecodeStatus::kDecoded) << r[0].error;
      expect_same(m, r[0].message, false);
      EXPECT_EQ(r[0].message.header.sequence, 7);
      EXPECT_EQ(r[0].message.header.sw_version, 17007);
    }
    {
      const auto r = decode_wire(oem7::encode_short_binary(m));
      ASSERT_EQ(r.size(), 1U);
      ASSERT_EQ(r[0].status, oem7::DecodeStatus::kDecoded) << r[0].error;
      expect_same(m, r[0].message, false);
    }
    for (const auto& text : {oem7::encode_ascii(m), oem7::encode_short_ascii(m)}) {
      const auto r = decode_wire(text);
      ASSERT_EQ(r.size(), 1U) << text;
      ASSERT_EQ(r[0].status, oem7::DecodeStatus::kDecoded) << r[0].error << " in " << text;
      expect_same(m, r[0].message, true);
    }
  }
}

TEST(Oem7, AsciiBestPosParsesAsPublishedByNovatel) {
  // OEM7 reference manual's BESTPOSA example, CRC recomputed over our copy of the text.
  std::string body =
      "BESTPOSA,COM1,0,83.5,FINESTEERING,1419,336148.000,02000040,6145,2724;SOL_COMPUTED,SINGLE,"
      "51.11636418888,-114.03832502118,1064.9520,-16.2712,WGS84,1.6961,1.3636,3.6449,\"\",0.000,"
      "0.000,8,8,8,8,0,06,00,03";
  char crc[16];
  std::snprintf(crc, sizeof crc, "*%08x\r\n",
                oem7_crc32({reinterpret_cast<const std::uint8_t*>(body.data()), body.size()}));
  const auto r = decode_wire("#" + body + crc);
  ASSERT_EQ(r.size(), 1U);
  ASSERT_EQ(r[0].status, oem7::DecodeStatus::kDecoded) << r[0].error;
  const auto& p = std::get<oem7::BestPos>(r[0].message.body);
  EXPECT_DOUBLE_EQ(p.lat_deg, 51.11636418888);
  EXPECT_DOUBLE_EQ(p.lon_deg, -114.03832502118);
  EXPECT_FLOAT_EQ(p.height_sigma_m, 3.6449F);
  EXPECT_EQ(p.pos_type, 16U);
  EXPECT_EQ(p.ext_sol_status, 6);
  EXPECT_EQ(r[0].message.header.week, 1419);
  EXPECT_EQ(r[0].message.header.ms, 336148000U);
}

TEST(Oem7, MalformedAsciiFieldIsAnErrorNamingIt) {
  std::string body =
      "BESTPOSA,COM1,0,83.5,FINESTEERING,1419,336148.000,02000040,6145,2724;SOL_COMPUTED,SINGLE,"
      "51.1x,-114.03832502118,1064.9520,-16.2712,WGS84,1.6961,1.3636,3.6449,\"\",0.000,"
      "0.000,8,8,8,8,0,06,00,03";
  char crc[16];
  std::snprintf(crc, sizeof crc, "*%08x\r\n",
                oem7_crc32({reinterpret_cast<const std::uint8_t*>(body.data()), body.size()}));
  const auto r = decode_wire("#" + body + crc);
  ASSERT_EQ(r.size(), 1U);
  ASSERT_EQ(r[0].status, oem7::DecodeStatus::kError);
  EXPECT_NE(r[0].error.find("BESTPOS field 3 (lat): '51.1x'"), std::string::npos) << r[0].error;
}

TEST(Oem7, ShortBinaryBodyIsAnErrorNotACrash) {
  auto m = message_with(sample_bodies()[0]);
  auto wire = oem7::encode_binary(m);
  // Rewrite the length to 40 bytes and fix the CRC: a well-framed but truncated BESTPOS.
  wire.resize(28 + 40);
  wire[8] = 40;
  wire[9] = 0;
  const auto crc = oem7_crc32(wire);
  for (int i = 0; i < 4; ++i) wire.push_back(static_cast<std::uint8_t>(crc >> (8 * i)));
  const auto r = decode_wire(wire);
  ASSERT_EQ(r.size(), 1U);
  ASSERT_EQ(r[0].status, oem7::DecodeStatus::kError);
  EXPECT_NE(r[0].error.find("BESTPOS: body is 40 bytes"), std::string::npos) << r[0].error;
}

TEST(Oem7, UnknownMessageIsSkippedByLengthAndTheNextOneDecoded) {
  auto unknown = oem7::encode_binary(message_with(sample_bodies()[1]));
  unknown[4] = 0x39;  // message id 0x0039 = 57, not one we decode
  unknown[5] = 0x00;
  unknown.resize(unknown.size() - 4);
  const auto crc = oem7_crc32(unknown);
  for (int i = 0; i < 4; ++i) unknown.push_back(static_cast<std::uint8_t>(crc >> (8 * i)));
  auto wire = unknown;
  const auto next = oem7::encode_binary(message_with(sample_bodies()[0]));
  wire.insert(wire.end(), next.begin(), next.end());
  const auto r = decode_wire(wire);
  ASSERT_EQ(r.size(), 2U);
  EXPECT_EQ(r[0].status, oem7::DecodeStatus::kUnsupported);
  EXPECT_EQ(r[0].message_id, 57);
  EXPECT_EQ(r[1].status, oem7::DecodeStatus::kDecoded);
}

TEST(Oem7Converter, BestPosBecomesAFixWithCovarianceAndUtc) {
  const auto m = message_with(sample_bodies()[0]);
  Oem7Converter converter;
  std::vector<GnssSample> out;
  converter.add(m, 123, [&](const GnssSample& s) { out.push_back(s); });
  ASSERT_EQ(out.size(), 1U);
  const auto& f = std::get<GnssFix>(out[0]);
  EXPECT_EQ(f.stamp_ns, 123);
  EXPECT_EQ(f.oem7_message_id, oem7::kBestPos);
  EXPECT_EQ(f.type, FixType::kRtkFixed);
  EXPECT_EQ(f.dimension, 3);
  EXPECT_NEAR(f.covariance_enu_m2[0], 1.3636 * 1.3636, 1e-5);  // east = lon sigma
  EXPECT_NEAR(f.covariance_enu_m2[4], 1.6961 * 1.6961, 1e-5);
  EXPECT_NEAR(f.alt_hae_m, 1064.952 - 16.2712, 1e-4);
  // GPS week 2237, 270605.25 s minus 18 leap seconds.
  EXPECT_EQ(f.utc_ns, gps_to_utc_ns(2237, 270605.25, 18.0));
  EXPECT_EQ(f.utc_ns,
            (3657LL * 86400 + 2237LL * 604800 + 270605 - 18) * 1'000'000'000 + 250'000'000);
}

// A corrupt header can carry any week (the fuzzer found 65535 * 604800 s overflowing int64 ns):
// such a time is unknown (0), never undefined arithmetic.
TEST(Oem7Converter, WeeksAndSecondsBeyondInt64NanosecondsGiveAnUnknownTime) {
  for (const std::uint16_t week : {std::uint16_t{14'800}, std::uint16_t{65'535}}) {
    auto m = message_with(sample_bodies()[0]);
    m.header.week = week;
    Oem7Converter converter;
    std::vector<GnssSample> out;
    converter.add(m, 1, [&](const GnssSample& s) { out.push_back(s); });
    ASSERT_EQ(out.size(), 1U);
    EXPECT_EQ(std::get<GnssFix>(out[0]).utc_ns, 0) << "week " << week;
  }
  EXPECT_GT(gps_to_utc_ns(14'600, 604'800.0, 18.0), gps_to_utc_ns(2237, 0.0));  // year 2259
  EXPECT_EQ(gps_to_utc_ns(-1, 0.0), 0);
  EXPECT_EQ(gps_to_utc_ns(2237, -0.5), 0);
  EXPECT_EQ(gps_to_utc_ns(2237, 604'800.5), 0);
  EXPECT_EQ(gps_to_utc_ns(2237, std::nan("")), 0);
  EXPECT_EQ(gps_to_utc_ns(2237, 1.0, std::numeric_limits<double>::infinity()), 0);
}

TEST(Oem7Converter, TimeLogWithAnImpossibleDateGivesAnUnknownTime) {
  const auto time_with = [](auto&& corrupt) {
    auto t = std::get<oem7::Time>(sample_bodies()[8]);
    corrupt(t);
    Oem7Converter converter;
    std::vector<GnssSample> out;
    converter.add(message_with(t), 1, [&](const GnssSample& s) { out.push_back(s); });
    EXPECT_EQ(out.size(), 1U);
    return out.empty() ? -1 : std::get<GnssTime>(out[0]).utc_ns;
  };
  EXPECT_EQ(time_with([](oem7::Time&) {}), 1'797'201'719'250'000'000);  // 2026-12-13T22:41:59.25Z
  EXPECT_EQ(time_with([](oem7::Time& t) { t.utc_year = 4'000'000'000U; }), 0);
  EXPECT_EQ(time_with([](oem7::Time& t) { t.utc_year = 1969; }), 0);
  EXPECT_EQ(time_with([](oem7::Time& t) { t.utc_day = 0; }), 0);
  EXPECT_EQ(time_with([](oem7::Time& t) { t.utc_hour = 24; }), 0);
  EXPECT_EQ(time_with([](oem7::Time& t) { t.utc_minute = 60; }), 0);
  EXPECT_EQ(time_with([](oem7::Time& t) { t.utc_ms = 61'000; }), 0);
}

TEST(Oem7Converter, CorrimusSumsBecomeRatesAtTheConfiguredImuRate) {
  oem7::Corrimus c;
  c.imu_data_count = 50;  // half a second of a 100 Hz IMU
  c.yaw_rate = 0.05;      // rad summed over the 50 samples
  c.vertical_acc = 0.5;   // m/s summed
  Oem7ConverterOptions options;
  options.imu_rate_hz = 100.0;
  Oem7Converter converter(options);
  std::vector<GnssSample> out;
  converter.add(message_with(c), 1, [&](const GnssSample& s) { out.push_back(s); });
  ASSERT_EQ(out.size(), 1U);
  const auto& imu = std::get<GnssImu>(out[0]);
  EXPECT_DOUBLE_EQ(imu.angular_rate_radps[2], 0.1);
  EXPECT_DOUBLE_EQ(imu.accel_mps2[2], 1.0);
}

TEST(Oem7Converter, InspvaxGivesFixVelocityAndAttitude) {
  const auto m = message_with(sample_bodies()[3]);
  Oem7Converter converter;
  std::vector<GnssSample> out;
  converter.add(m, 5, [&](const GnssSample& s) { out.push_back(s); });
  ASSERT_EQ(out.size(), 3U);
  const auto& v = std::get<GnssVelocity>(out[1]);
  EXPECT_DOUBLE_EQ(v.east_mps, -2.25);
  EXPECT_NEAR(v.speed_mps, std::hypot(1.5, 2.25), 1e-12);
  const auto& a = std::get<GnssAttitude>(out[2]);
  EXPECT_NEAR(a.azimuth_rad, 90.001353 * std::numbers::pi / 180, 1e-12);
  EXPECT_NEAR(a.sigma_rad[2], 0.05 * std::numbers::pi / 180, 1e-8);
}

// A corrupt header claiming a 60000-byte body: the frames behind it come out at once (the
// claim is beyond the longest real log) and, for a claim within it, at the end of the input.
TEST(Oem7, ACorruptLengthFieldHoldsBackNoFrames) {
  const auto good = oem7::encode_binary(message_with(sample_bodies()[0]));
  for (const std::uint16_t claimed : {std::uint16_t{60000}, std::uint16_t{20000}}) {
    auto corrupt = good;
    corrupt[8] = static_cast<std::uint8_t>(claimed & 0xFF);
    corrupt[9] = static_cast<std::uint8_t>(claimed >> 8);
    std::vector<std::uint8_t> wire = corrupt;
    for (int i = 0; i < 5; ++i) wire.insert(wire.end(), good.begin(), good.end());
    Framer framer;
    std::size_t frames = 0;
    framer.feed(wire, [&](const Frame&) { ++frames; });
    if (claimed == 60000) {
      EXPECT_EQ(frames, 5U) << "before the end of input";
    }
    framer.finish([&](const Frame&) { ++frames; });
    EXPECT_EQ(frames, 5U) << claimed;
    EXPECT_EQ(framer.stats().error(FrameError::kOem7BinaryBadLength), 1U) << claimed;
  }
}

}  // namespace
}  // namespace zeus::gnss
