// NovAtel OEM7 files from novatel_edie and novatel_oem7_driver: every frame found by an
// independent scan (own bitwise CRC) is framed by us, decoded fields match the raw bytes at
// their documented offsets, and after the EDIE sync-error damage every valid message is recovered.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>

#include "corpus_util.hpp"
#include "zeus/gnss/decoder.hpp"
#include "zeus/gnss/framer.hpp"
#include "zeus/gnss/oem7.hpp"

namespace zeus::gnss {
namespace {

// Bit-at-a-time CRC (no table) so the test does not share code with the framer.
std::uint32_t crc_bitwise(const std::uint8_t* p, std::size_t n) {
  std::uint32_t crc = 0;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int b = 0; b < 8; ++b) crc = (crc >> 1) ^ (0xEDB88320U & (0U - (crc & 1U)));
  }
  return crc;
}

struct RawFrame {
  std::uint16_t id;
  std::size_t offset;
  std::size_t header_bytes;
  std::size_t body_bytes;
};

// Independent scan: sync, lengths from the header, CRC over header + body.
std::vector<RawFrame> scan(const std::vector<std::uint8_t>& d) {
  std::vector<RawFrame> frames;
  for (std::size_t i = 0; i + 12 <= d.size(); ++i) {
    if (d[i] != 0xAA || d[i + 1] != 0x44 || (d[i + 2] != 0x12 && d[i + 2] != 0x13)) continue;
    const bool is_long = d[i + 2] == 0x12;
    const std::size_t hl = is_long ? d[i + 3] : 12;
    const std::size_t bl = is_long ? (d[i + 8] | d[i + 9] << 8) : d[i + 3];
    const std::size_t total = hl + bl + 4;
    if (i + total > d.size()) continue;
    std::uint32_t crc = 0;
    std::memcpy(&crc, d.data() + i + hl + bl, 4);
    if (crc != crc_bitwise(d.data() + i, hl + bl)) continue;
    frames.push_back({static_cast<std::uint16_t>(d[i + 4] | d[i + 5] << 8), i, hl, bl});
    i += total - 1;
  }
  return frames;
}

template <class T>
T raw_at(const std::vector<std::uint8_t>& d, const RawFrame& f, std::size_t body_offset) {
  T v;
  std::memcpy(&v, d.data() + f.offset + f.header_bytes + body_offset, sizeof v);
  return v;
}

struct Decoded {
  std::vector<oem7::Message> messages;
  FramerStats framer;
  DecoderStats stats;
};

Decoded decode_all(const std::vector<std::uint8_t>& bytes, std::size_t chunk) {
  Decoded out;
  Framer framer;
  std::uint64_t field_errors = 0;
  for (std::size_t i = 0; i < bytes.size(); i += chunk) {
    const auto n = std::min(chunk, bytes.size() - i);
    framer.feed({bytes.data() + i, n}, [&](const Frame& f) {
      const auto r = oem7::decode(f);
      if (r.status == oem7::DecodeStatus::kDecoded) out.messages.push_back(r.message);
      if (r.status == oem7::DecodeStatus::kError) {
        ++field_errors;
        ADD_FAILURE() << r.error;
      }
    });
  }
  framer.finish();
  out.framer = framer.stats();
  EXPECT_EQ(field_errors, 0U);
  return out;
}

const char* const kCleanFiles[] = {
    "novatel_oem7_driver_align.gps",    "novatel_oem7_driver_bestpos.gps",
    "novatel_oem7_driver_ins1.gps",     "novatel_oem7_driver_ins2.gps",
    "novatel_oem7_driver_rxstatus.gps", "novatel_oem7_driver_time.gps",
    "novatel_edie_BESTUTMBIN.GPS",
};

TEST(Oem7Corpus, EveryCrcVerifiedAndEveryFrameFound) {
  const auto dir = test::shared_gnss_dir("oem7");
  ZEUS_REQUIRE_CORPUS(dir);
  for (const char* name : kCleanFiles) {
    SCOPED_TRACE(name);
    const auto bytes = test::read_bytes(dir / name);
    const auto expected = scan(bytes);
    ASSERT_FALSE(expected.empty());
    for (const std::size_t chunk :
         {bytes.size(), std::size_t{1}, std::size_t{7}, std::size_t{1000}}) {
      const auto got = decode_all(bytes, chunk);
      const auto frames =
          got.framer.frame(FrameKind::kOem7Binary) + got.framer.frame(FrameKind::kOem7ShortBinary);
      EXPECT_EQ(frames, expected.size()) << "chunk " << chunk;
      EXPECT_EQ(got.framer.error(FrameError::kOem7BinaryCrc), 0U);
    }
    std::printf("[ oem7     ] %s: %zu frames, all CRCs verified\n", name, expected.size());
  }
}

TEST(Oem7Corpus, BestPosAndInspvaxFieldsMatchTheirOffsets) {
  const auto dir = test::shared_gnss_dir("oem7");
  ZEUS_REQUIRE_CORPUS(dir);
  const auto bytes = test::read_bytes(dir / "novatel_oem7_driver_bestpos.gps");
  const auto raw = scan(bytes);
  const auto got = decode_all(bytes, bytes.size());
  std::map<std::uint16_t, std::vector<const oem7::Message*>> by_id;
  for (const auto& m : got.messages) by_id[m.header.message_id].push_back(&m);
  std::map<std::uint16_t, std::size_t> seen;
  int bestpos = 0;
  int inspvax = 0;
  for (const auto& f : raw) {
    const std::size_t k = seen[f.id]++;
    if (f.id == oem7::kBestPos) {
      const auto& m = std::get<oem7::BestPos>(by_id.at(f.id).at(k)->body);
      EXPECT_EQ(m.lat_deg, raw_at<double>(bytes, f, 8));
      EXPECT_EQ(m.lon_deg, raw_at<double>(bytes, f, 16));
      EXPECT_EQ(m.height_msl_m, raw_at<double>(bytes, f, 24));
      EXPECT_EQ(m.lat_sigma_m, raw_at<float>(bytes, f, 40));
      EXPECT_EQ(m.lon_sigma_m, raw_at<float>(bytes, f, 44));
      EXPECT_EQ(m.height_sigma_m, raw_at<float>(bytes, f, 48));
      // Plausible: a receiver near Calgary (NovAtel's home), sigmas positive and small.
      EXPECT_NEAR(m.lat_deg, 51.15, 0.5);
      EXPECT_NEAR(m.lon_deg, -114.03, 0.5);
      EXPECT_GT(m.lat_sigma_m, 0.0F);
      EXPECT_LT(m.lat_sigma_m, 100.0F);
      if (bestpos == 0) {
        std::printf("[ oem7     ] BESTPOS lat %.9f lon %.9f h %.3f sigmas %.3f %.3f %.3f\n",
                    m.lat_deg, m.lon_deg, m.height_msl_m, m.lat_sigma_m, m.lon_sigma_m,
                    m.height_sigma_m);
      }
      ++bestpos;
    }
    if (f.id == oem7::kInspvax) {
      const auto& m = std::get<oem7::Inspvax>(by_id.at(f.id).at(k)->body);
      EXPECT_EQ(m.roll_deg, raw_at<double>(bytes, f, 60));
      EXPECT_EQ(m.pitch_deg, raw_at<double>(bytes, f, 68));
      EXPECT_EQ(m.azimuth_deg, raw_at<double>(bytes, f, 76));
      EXPECT_GE(m.azimuth_deg, 0.0);
      EXPECT_LT(m.azimuth_deg, 360.0);
      EXPECT_LT(std::fabs(m.roll_deg), 90.0);
      EXPECT_EQ(m.azimuth_sigma_deg, raw_at<float>(bytes, f, 116));
      std::printf("[ oem7     ] INSPVAX roll %.6f pitch %.6f azimuth %.6f deg\n", m.roll_deg,
                  m.pitch_deg, m.azimuth_deg);
      ++inspvax;
    }
  }
  EXPECT_EQ(bestpos, 5);
  EXPECT_EQ(inspvax, 2);
}

TEST(Oem7Corpus, EveryKnownLogDecodesAndUnknownOnesAreSkippedByLength) {
  const auto dir = test::shared_gnss_dir("oem7");
  ZEUS_REQUIRE_CORPUS(dir);
  for (const char* name : kCleanFiles) {
    SCOPED_TRACE(name);
    const auto bytes = test::read_bytes(dir / name);
    GnssDecoder decoder;
    std::size_t samples = 0;
    decoder.feed(bytes, 1, [&](const GnssSample&) { ++samples; });
    decoder.finish();
    const auto& s = decoder.stats();
    EXPECT_EQ(s.error_total(), 0U) << s.last_error;
    EXPECT_EQ(s.framer.frame(FrameKind::kOem7Binary) + s.framer.frame(FrameKind::kOem7ShortBinary),
              scan(bytes).size());
    // Every OEM7 frame (binary or ASCII, e.g. EDIE's #BESTUTMA/#VERSIONA) is decoded or skipped.
    EXPECT_EQ(s.oem7_decoded + s.oem7_unsupported,
              s.framer.frame_total() - s.framer.frame(FrameKind::kNmea));
    std::printf("[ oem7     ] %s: %llu decoded, %llu unknown skipped, %zu samples\n", name,
                static_cast<unsigned long long>(s.oem7_decoded),
                static_cast<unsigned long long>(s.oem7_unsupported), samples);
  }
}

// EDIE's sync-error files hold a frame whose header claims an impossible length (binary) or a
// line that never ends (ASCII). Valid messages that follow the damage must all come out.
TEST(Oem7Corpus, EveryValidMessageAfterFramingDamageIsRecovered) {
  const auto dir = test::shared_gnss_dir("oem7");
  ZEUS_REQUIRE_CORPUS(dir);
  const auto valid = test::read_bytes(dir / "novatel_oem7_driver_bestpos.gps");
  const auto expected = scan(valid).size();
  for (const char* damage :
       {"novatel_edie_binary_sync_error.BIN", "novatel_edie_short_binary_sync_error.BIN",
        "novatel_edie_ascii_sync_error.ASC"}) {
    SCOPED_TRACE(damage);
    auto bytes = test::read_bytes(dir / damage);
    ASSERT_FALSE(bytes.empty());
    bytes.insert(bytes.end(), valid.begin(), valid.end());
    for (const std::size_t chunk : {bytes.size(), std::size_t{13}, std::size_t{4096}}) {
      const auto got = decode_all(bytes, chunk);
      EXPECT_EQ(
          got.framer.frame(FrameKind::kOem7Binary) + got.framer.frame(FrameKind::kOem7ShortBinary),
          expected)
          << "chunk " << chunk;
      EXPECT_GE(got.framer.error_total(), 1U) << "the damage itself must be counted";
    }
    std::printf("[ oem7     ] %s + %zu valid frames: all recovered\n", damage, expected);
  }
}

}  // namespace
}  // namespace zeus::gnss
