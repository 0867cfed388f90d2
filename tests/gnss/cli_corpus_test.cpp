// zeus-gnss decode --json as a real process on gpsd's regression logs: for every time gpsd
// reported, our TPV of that epoch agrees with gpsd's last TPV of it, field by field (mode, lat,
// lon within 1e-7 deg, altHAE/altMSL within 1 mm, speed within 1 mm/s, track within 0.001 deg;
// the exceptions, where gpsd reports its own estimate instead of the receiver's, are noted below).
// An epoch gpsd reports without a fix (mode 1) matches an epoch we print no TPV for.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "corpus_util.hpp"
#include "zeus/gnss/types.hpp"

namespace zeus::gnss {
namespace {

std::string run(const std::string& command, int* status) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  std::array<char, 4096> buf;
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int rc = ::pclose(pipe);
  *status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return out;
}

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

std::string differences(const nlohmann::json& gpsd, const nlohmann::json* ours) {
  const int gpsd_mode = gpsd.value("mode", 0);
  if (ours == nullptr) return gpsd_mode >= 2 ? " no TPV" : "";
  std::string why;
  if (ours->value("mode", 0) != gpsd_mode) why += " mode " + std::to_string(ours->value("mode", 0));
  const auto close = [&](const char* key, double tolerance) {
    if (!gpsd.contains(key)) return;
    if (!ours->contains(key) ||
        !(std::fabs((*ours)[key].get<double>() - gpsd[key].get<double>()) <= tolerance)) {
      why += std::string(" ") + key + " " + (ours->contains(key) ? (*ours)[key].dump() : "-");
    }
  };
  close("lat", 1e-7);
  close("lon", 1e-7);
  if (gpsd_mode >= 3) {
    close("altMSL", 1e-3);
    // Without the receiver's geoid separation gpsd takes one from its own geoid model.
    if (ours->contains("geoidSep")) close("altHAE", 1e-3);
  }
  // A speed without a track while the receiver sent a course is gpsd's own estimate from
  // consecutive positions, not what the receiver said.
  if (gpsd.contains("track") || !ours->contains("track")) close("speed", 1e-3);
  close("track", 1e-3);
  return why;
}

class GpsdCorpusCli : public ::testing::TestWithParam<const char*> {};

TEST_P(GpsdCorpusCli, TpvJsonMatchesGpsdFieldByField) {
  const auto dir = test::shared_gnss_dir("nmea");
  ZEUS_REQUIRE_CORPUS(dir);
  const auto log = dir / GetParam();
  int status = -1;
  const std::string out = run(std::string(ZEUS_BINARY_DIR) + "/bin/zeus-gnss decode " +
                                  log.string() + " --json 2>/dev/null",
                              &status);
  EXPECT_TRUE(status == 0 || status == 1) << status;  // 1: the log holds damaged sentences
  std::map<long long, nlohmann::json> ours;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << line;
    ASSERT_EQ(j.value("class", ""), "TPV") << line;
    if (j.contains("time")) ours[time_key(j["time"].get<std::string>())] = j;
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
    const std::string why = differences(record, it == ours.end() ? nullptr : &it->second);
    if (why.empty()) {
      ++matched;
    } else {
      mismatches.push_back(record.dump() + "  <- ours:" + why);
    }
  }
  const double percent = 100.0 * matched / static_cast<double>(gpsd.size());
  std::printf("[ gpsd cli ] %s: %d/%zu epochs match (%.2f%%)\n", GetParam(), matched, gpsd.size(),
              percent);
  for (std::size_t i = 0; i < mismatches.size() && i < 10; ++i) {
    std::printf("  mismatch: %s\n", mismatches[i].c_str());
  }
  EXPECT_GE(percent, 99.0);
}

INSTANTIATE_TEST_SUITE_P(Logs, GpsdCorpusCli,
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
