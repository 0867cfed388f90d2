// gpsd's regression logs: the fix we assemble after each sentence must match the TPV record
// gpsd printed after that same sentence (mode, time, lat/lon within 1e-7 deg, altitude).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "corpus_util.hpp"
#include "zeus/gnss/framer.hpp"
#include "zeus/gnss/nmea.hpp"
#include "zeus/gnss/nmea_assembler.hpp"

namespace zeus::gnss {
namespace {

struct Step {
  std::string sentence;
  GnssFix fix;
};

// Runs the raw log through the real framer, decoder and assembler as one byte stream.
std::vector<Step> run_log(const std::filesystem::path& log) {
  std::vector<Step> steps;
  Framer framer;
  NmeaAssembler assembler;
  const auto bytes = test::read_bytes(log);
  framer.feed(bytes, [&](const Frame& frame) {
    const auto result = nmea::decode(frame.text());
    if (result.status == nmea::DecodeStatus::kDecoded) assembler.add(result.sentence, 1, {});
    steps.push_back({std::string(frame.text()), assembler.current()});
  });
  return steps;
}

// "2034-11-01T17:19:26.000Z" -> ns since 1970.
std::int64_t parse_iso_ns(const std::string& s) {
  int y = 0, mo = 0, d = 0, h = 0, mi = 0;
  double sec = 0;
  if (std::sscanf(s.c_str(), "%d-%d-%dT%d:%d:%lfZ", &y, &mo, &d, &h, &mi, &sec) != 6) return -1;
  return days_from_civil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d)) *
             86'400'000'000'000 +
         (static_cast<std::int64_t>(h) * 3600 + mi * 60) * 1'000'000'000 + std::llround(sec * 1e9);
}

// gpsd moves receiver dates earlier than its build date forward by 1024-week GPS rollovers.
bool same_time_modulo_rollover(std::int64_t ours, std::int64_t gpsd) {
  constexpr std::int64_t kRolloverNs = 1024LL * 7 * 86'400'000'000'000;
  return (gpsd - ours) % kRolloverNs == 0;
}

struct Score {
  int records = 0;
  int matched = 0;
  std::vector<std::string> mismatches;
};

Score compare(const std::filesystem::path& log) {
  const auto steps = run_log(log);
  Score score;
  std::size_t next = 0;
  const GnssFix* fix = nullptr;
  for (const auto& line : test::read_lines(log.string() + ".chk")) {
    if (line.empty()) continue;
    if (line[0] == '$' || line[0] == '!') {
      for (std::size_t i = next; i < steps.size(); ++i) {
        if (steps[i].sentence == line) {
          fix = &steps[i].fix;
          next = i + 1;
          break;
        }
      }
      continue;
    }
    if (line[0] != '{') continue;
    const auto tpv = nlohmann::json::parse(line, nullptr, false);
    if (tpv.is_discarded() || tpv.value("class", "") != "TPV") continue;
    ++score.records;
    std::string why;
    if (fix == nullptr) {
      why = "no sentence before it";
    } else {
      if (tpv.value("mode", 0) != fix->dimension) {
        why += " mode " + std::to_string(fix->dimension);
      }
      if (tpv.contains("time")) {
        if (!fix->utc_has_date ||
            !same_time_modulo_rollover(fix->utc_ns, parse_iso_ns(tpv["time"].get<std::string>()))) {
          why += " time " + std::to_string(fix->utc_ns);
        }
      }
      if (tpv.contains("lat") && !(std::fabs(tpv["lat"].get<double>() - fix->lat_deg) <= 1e-7 &&
                                   std::fabs(tpv["lon"].get<double>() - fix->lon_deg) <= 1e-7)) {
        char buf[96];
        std::snprintf(buf, sizeof buf, " lat/lon %.9f %.9f", fix->lat_deg, fix->lon_deg);
        why += buf;
      }
      const char* alt_key = tpv.contains("altMSL") ? "altMSL" : "alt";
      if (tpv.contains(alt_key) &&
          !(std::fabs(tpv[alt_key].get<double>() - fix->alt_msl_m) <= 1e-3)) {
        why += " alt " + std::to_string(fix->alt_msl_m);
      }
    }
    if (why.empty()) {
      ++score.matched;
    } else {
      score.mismatches.push_back(line + "  <- ours:" + why);
    }
  }
  return score;
}

class GpsdCorpus : public ::testing::TestWithParam<const char*> {};

TEST_P(GpsdCorpus, FixesMatchGpsdTpvRecords) {
  const auto dir = test::shared_gnss_dir("nmea");
  ZEUS_REQUIRE_CORPUS(dir);
  const auto score = compare(dir / GetParam());
  ASSERT_GT(score.records, 0);
  const double percent = 100.0 * score.matched / score.records;
  std::printf("[ gpsd     ] %s: %d/%d TPV records match (%.2f%%)\n", GetParam(), score.matched,
              score.records, percent);
  for (std::size_t i = 0; i < score.mismatches.size() && i < 10; ++i) {
    std::printf("  mismatch: %s\n", score.mismatches[i].c_str());
  }
  EXPECT_GE(percent, 99.0);
}

INSTANTIATE_TEST_SUITE_P(Logs, GpsdCorpus,
                         ::testing::Values("gpsd_hemi.log", "gpsd_neo-m8n.log",
                                           "gpsd_sirfstarv-nmea.log", "gpsd_telit-he910.log",
                                           "gpsd_ublox-zed-f9p-nmea.log"),
                         [](const auto& param_info) {
                           std::string name = param_info.param;
                           for (auto& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace zeus::gnss
