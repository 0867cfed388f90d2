// gpsd's regression logs: the fix we assemble after each sentence must match the TPV record
// gpsd printed after that same sentence (mode, time, lat/lon within 1e-7 deg, altitude).
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "corpus_util.hpp"
#include "gpsd_logs.hpp"
#include "tpv_compare.hpp"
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

// The assembled fix in TPV terms: it always has a position and an altitude, a time once the
// date is known.
test::OurTpv tpv_of(const GnssFix& fix) {
  test::OurTpv tpv;
  tpv.mode = fix.dimension;
  if (fix.utc_has_date) tpv.time_ns = fix.utc_ns;
  tpv.lat = fix.lat_deg;
  tpv.lon = fix.lon_deg;
  tpv.alt_msl = fix.alt_msl_m;
  return tpv;
}

// gpsd's record after a sentence against the fix after it: mode, time, position and altitude
// (older logs write it "alt"), in 2D too.
constexpr test::TpvRules kRules{.unsaid = "no sentence before it",
                                .unsaid_without_fix_matches = false,
                                .time = true,
                                .altitude_in_2d = true,
                                .legacy_alt_key = true};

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
    std::optional<test::OurTpv> ours;
    if (fix != nullptr) ours = tpv_of(*fix);
    const std::string why = test::tpv_differences(tpv, ours ? &*ours : nullptr, kRules);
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
  test::expect_gpsd_agreement("gpsd", GetParam(), score.matched, score.records, score.mismatches);
}

INSTANTIATE_TEST_SUITE_P(Logs, GpsdCorpus, test::kGpsdLogs, test::gpsd_log_test_name);

}  // namespace
}  // namespace zeus::gnss
