// Where the shared public DBC corpora live; tests using them GTEST_SKIP when absent.
#pragma once

#include <filesystem>
#include <string>

namespace zeus::dbc::test {

inline std::filesystem::path corpus_dir(const std::string& sub) {
  return std::filesystem::path(ZEUS_SHARED_DATA) / "dbc" / sub;
}

#define ZEUS_REQUIRE_CORPUS(dir)                                                    \
  do {                                                                              \
    if (!std::filesystem::is_directory(dir)) {                                      \
      GTEST_SKIP() << "shared corpus " << (dir) << " not present (../shared/data)"; \
    }                                                                               \
  } while (false)

}  // namespace zeus::dbc::test
