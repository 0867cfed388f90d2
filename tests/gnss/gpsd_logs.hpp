// The gpsd regression logs both corpus tests hold zeus against (the assembler and zeus-gnss's
// --json output), their test names, and the one way a log's score is reported and judged.
#pragma once

#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <string>
#include <vector>

namespace zeus::gnss::test {

inline const auto kGpsdLogs =
    ::testing::Values("gpsd_hemi.log", "gpsd_neo-m8n.log", "gpsd_sirfstarv-nmea.log",
                      "gpsd_telit-he910.log", "gpsd_ublox-zed-f9p-nmea.log");

inline std::string gpsd_log_test_name(const ::testing::TestParamInfo<const char*>& info) {
  std::string name = info.param;
  for (auto& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

// Prints `matched` of `total` for `log` with the first mismatches; at least 99 % must match.
inline void expect_gpsd_agreement(const char* label, const char* log, int matched, int total,
                                  const std::vector<std::string>& mismatches) {
  ASSERT_GT(total, 0) << log;
  const double percent = 100.0 * matched / total;
  std::printf("[ %-8s ] %s: %d/%d TPV records match (%.2f%%)\n", label, log, matched, total,
              percent);
  for (std::size_t i = 0; i < mismatches.size() && i < 10; ++i) {
    std::printf("  mismatch: %s\n", mismatches[i].c_str());
  }
  EXPECT_GE(percent, 99.0) << log;
}

}  // namespace zeus::gnss::test
