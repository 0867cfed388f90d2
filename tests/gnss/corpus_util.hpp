// Helpers shared by the GNSS corpus tests: locating ../shared/data and reading files whole.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace zeus::gnss::test {

inline std::filesystem::path shared_gnss_dir(const char* sub) {
  return std::filesystem::path(ZEUS_SHARED_DATA) / "gnss" / sub;
}

inline std::vector<std::uint8_t> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline std::vector<std::string> read_lines(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

}  // namespace zeus::gnss::test

#define ZEUS_REQUIRE_CORPUS(dir)                                                           \
  do {                                                                                     \
    if (!std::filesystem::is_directory(dir)) {                                             \
      GTEST_SKIP() << "shared corpus " << (dir) << " is absent (expected ../shared/data)"; \
    }                                                                                      \
  } while (0)
