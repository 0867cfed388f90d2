// pynmeagps' damaged logs (bad checksums, bad headers, truncated lines, binary UBX mixed in):
// every bad sentence is rejected and counted, every good one is kept. The expected counts
// come from a separate line-by-line check written here, not from the framer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "corpus_util.hpp"
#include "zeus/gnss/decoder.hpp"
#include "zeus/gnss/framer.hpp"

namespace zeus::gnss {
namespace {

struct Expected {
  std::uint64_t good = 0;
  std::uint64_t bad = 0;
};

bool good_line(const std::string& line) {
  const auto star = line.rfind('*');
  if (star == std::string::npos || star + 3 != line.size()) return false;
  unsigned sum = 0;
  for (std::size_t i = 1; i < star; ++i) sum ^= static_cast<unsigned char>(line[i]);
  unsigned given = 0;
  if (std::sscanf(line.c_str() + star + 1, "%2X", &given) != 1 ||
      !std::isxdigit(static_cast<unsigned char>(line[star + 1])) ||
      !std::isxdigit(static_cast<unsigned char>(line[star + 2])) || given != sum) {
    return false;
  }
  const auto address = line.substr(1, line.find(',') - 1);
  return address.size() >= 2 && address.size() <= 8 &&
         std::all_of(address.begin(), address.end(), [](char c) {
           return std::isupper(static_cast<unsigned char>(c)) ||
                  std::isdigit(static_cast<unsigned char>(c));
         });
}

Expected count_lines(const std::filesystem::path& path) {
  Expected e;
  for (const auto& raw : test::read_lines(path)) {
    // A sentence may follow binary UBX bytes on the same line: it is the printable tail that
    // starts with '$'. Lines with no such tail are binary only.
    std::size_t start = raw.size();
    while (start > 0 && std::isprint(static_cast<unsigned char>(raw[start - 1]))) --start;
    const auto dollar = raw.find('$', start);
    if (dollar == std::string::npos) continue;
    const auto line = raw.substr(dollar);
    if (good_line(line)) {
      ++e.good;
    } else {
      ++e.bad;
    }
  }
  return e;
}

class PynmeagpsCorpus : public ::testing::TestWithParam<const char*> {};

TEST_P(PynmeagpsCorpus, BadSentencesRejectedAndCountedGoodOnesKept) {
  const auto dir = test::shared_gnss_dir("nmea");
  ZEUS_REQUIRE_CORPUS(dir);
  const auto path = dir / GetParam();
  const auto expected = count_lines(path);
  const auto bytes = test::read_bytes(path);
  for (const std::size_t chunk : {bytes.size(), std::size_t{1}, std::size_t{17}}) {
    GnssDecoder decoder;
    for (std::size_t i = 0; i < bytes.size(); i += chunk) {
      decoder.feed({bytes.data() + i, std::min(chunk, bytes.size() - i)}, 1, {});
    }
    decoder.finish();
    const auto& s = decoder.stats();
    const auto& f = s.framer;
    const auto nmea_errors =
        f.error(FrameError::kNmeaChecksum) + f.error(FrameError::kNmeaNoChecksum) +
        f.error(FrameError::kNmeaBadHeader) + f.error(FrameError::kNmeaTruncated) +
        f.error(FrameError::kNmeaTooLong);
    EXPECT_EQ(f.frame(FrameKind::kNmea), expected.good) << "chunk " << chunk;
    EXPECT_EQ(nmea_errors, expected.bad) << "chunk " << chunk << " last: " << s.last_error;
    EXPECT_EQ(s.nmea_decoded + s.nmea_unsupported, expected.good);
    EXPECT_EQ(s.nmea_field_errors, 0U) << s.last_error;
    if (chunk == bytes.size()) {
      std::printf(
          "[ pynmeagps] %s: %llu good kept, %llu bad rejected (checksum %llu, header %llu, "
          "truncated %llu, no checksum %llu), %llu bytes between frames skipped (line ends, UBX)\n",
          GetParam(), static_cast<unsigned long long>(f.frame(FrameKind::kNmea)),
          static_cast<unsigned long long>(nmea_errors),
          static_cast<unsigned long long>(f.error(FrameError::kNmeaChecksum)),
          static_cast<unsigned long long>(f.error(FrameError::kNmeaBadHeader)),
          static_cast<unsigned long long>(f.error(FrameError::kNmeaTruncated)),
          static_cast<unsigned long long>(f.error(FrameError::kNmeaNoChecksum)),
          static_cast<unsigned long long>(f.skipped_bytes));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Logs, PynmeagpsCorpus,
    ::testing::Values("pynmeagps_pygpsdata-BADHDR.log", "pynmeagps_pygpsdata-badeof.log",
                      "pynmeagps_pygpsdata-mixed.log", "pynmeagps_pygpsdata-nmea4.log",
                      "pynmeagps_pygpsdata-nmeabadck.log", "pynmeagps_pygpsdata-nmeabadck2.log",
                      "pynmeagps_septentriox5_nmea.log", "pynmeagps_trimble_nmea.log"),
    [](const auto& param_info) {
      std::string name = param_info.param;
      for (auto& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

}  // namespace
}  // namespace zeus::gnss
