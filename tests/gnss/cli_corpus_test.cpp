// zeus-gnss decode --json as a real process on gpsd's regression logs: for every time gpsd
// reported, our TPV of that epoch agrees with gpsd's last TPV of it, field by field (mode, lat,
// lon within 1e-7 deg, altHAE/altMSL within 1 mm, speed within 1 mm/s, track within 0.001 deg;
// the exceptions, where gpsd reports its own estimate instead of the receiver's, are noted in
// tpv_compare.hpp).
// An epoch gpsd reports without a fix (mode 1) matches an epoch we print no TPV for.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "corpus_util.hpp"
#include "gpsd_logs.hpp"
#include "tpv_compare.hpp"
#include "zeus/gnss/types.hpp"
#include "zeus/testing/command.hpp"

namespace zeus::gnss {
namespace {

// "2034-11-01T17:19:26.000Z" -> ms since 1970, modulo gpsd's 1024-week rollover correction.
long long time_key(const std::string& s) {
  int y = 0, mo = 0, d = 0, h = 0, mi = 0;
  double sec = 0;
  if (std::sscanf(s.c_str(), "%d-%d-%dT%d:%d:%lfZ", &y, &mo, &d, &h, &mi, &sec) != 6) return -1;
  const long long days = days_from_civil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d));
  const long long ms = (days * 86400 + h * 3600 + mi * 60) * 1000 + std::llround(sec * 1000);
  constexpr long long kRolloverMs = 1024LL * 7 * 86400 * 1000;
  return ((ms % kRolloverMs) + kRolloverMs) % kRolloverMs;
}

// A TPV line of zeus-gnss --json in the comparator's terms.
test::OurTpv tpv_of(const nlohmann::json& j) {
  test::OurTpv tpv;
  tpv.mode = j.value("mode", 0);
  const auto number = [&](const char* key) {
    return j.contains(key) ? std::optional<double>(j[key].get<double>()) : std::nullopt;
  };
  tpv.lat = number("lat");
  tpv.lon = number("lon");
  tpv.alt_msl = number("altMSL");
  tpv.alt_hae = number("altHAE");
  tpv.speed = number("speed");
  tpv.track = number("track");
  tpv.has_geoid_sep = j.contains("geoidSep");
  return tpv;
}

// The epochs are matched by time; gpsd's epochs without a fix need no TPV of ours; the
// altitudes in 3D, speed and track are compared too.
constexpr test::TpvRules kRules{.hae_speed_track = true};

class GpsdCorpusCli : public ::testing::TestWithParam<const char*> {};

TEST_P(GpsdCorpusCli, TpvJsonMatchesGpsdFieldByField) {
  const auto dir = test::shared_gnss_dir("nmea");
  ZEUS_REQUIRE_CORPUS(dir);
  const auto log = dir / GetParam();
  const zeus::testing::CommandResult run =
      zeus::testing::run_command(std::string(ZEUS_BINARY_DIR) + "/bin/zeus-gnss decode " +
                                 log.string() + " --json 2>/dev/null");
  const std::string& out = run.out;
  EXPECT_TRUE(run.status == 0 || run.status == 1)
      << run.status;  // 1: the log holds damaged sentences
  std::map<long long, test::OurTpv> ours;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << line;
    ASSERT_EQ(j.value("class", ""), "TPV") << line;
    if (j.contains("time")) ours[time_key(j["time"].get<std::string>())] = tpv_of(j);
  }
  ASSERT_FALSE(ours.empty()) << out;
  std::map<long long, nlohmann::json> gpsd;  // the last TPV gpsd printed for each time
  for (const auto& line : test::read_lines(log.string() + ".chk")) {
    if (line.empty() || line[0] != '{') continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || j.value("class", "") != "TPV" || !j.contains("time")) continue;
    gpsd[time_key(j["time"].get<std::string>())] = j;
  }
  ASSERT_FALSE(gpsd.empty());
  int matched = 0;
  std::vector<std::string> mismatches;
  for (const auto& [key, record] : gpsd) {
    const auto it = ours.find(key);
    const test::OurTpv* said = it == ours.end() ? nullptr : &it->second;
    const std::string why = test::tpv_differences(record, said, kRules);
    if (why.empty()) {
      ++matched;
    } else {
      mismatches.push_back(record.dump() + "  <- ours:" + why);
    }
  }
  test::expect_gpsd_agreement("gpsd cli", GetParam(), matched, static_cast<int>(gpsd.size()),
                              mismatches);
}

INSTANTIATE_TEST_SUITE_P(Logs, GpsdCorpusCli, test::kGpsdLogs, test::gpsd_log_test_name);

}  // namespace
}  // namespace zeus::gnss
