// Helpers shared by the vehicle tests: shipped profile paths and throw-away profile files.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "zeus/vehicle/profile.hpp"
#include "zeus/vehicle_adapter/profile.hpp"

namespace zeus::vehicle::testing {

inline std::filesystem::path source_dir() {
  return ZEUS_SOURCE_DIR;
}
inline std::filesystem::path zeus_dbw_yaml() {
  return source_dir() / "daemon/profiles/zeus_dbw.yaml";
}
inline std::filesystem::path gm_yaml() {
  return source_dir() / "daemon/profiles/gm_global_a.yaml";
}
inline std::filesystem::path gm_dbc() {
  return std::filesystem::path(ZEUS_SHARED_DATA) / "dbc/opendbc_gm/gm_global_a_powertrain.dbc";
}

// The profile as the daemon loads it: the car's side and the safety core's limits.
inline vehicle_adapter::SafetyProfile load_or_die(const std::filesystem::path& yaml,
                                                  const LoadOptions& options = {}) {
  auto loaded = vehicle_adapter::load_profile(yaml, options);
  if (!loaded) throw std::runtime_error(loaded.error_message());
  return std::move(loaded).value();
}

// The car's side alone, as the simulator loads it.
inline Profile load_car_or_die(const std::filesystem::path& yaml, const LoadOptions& options = {}) {
  auto loaded = load_profile(yaml, options);
  if (!loaded) throw std::runtime_error(loaded.error_message());
  return std::move(loaded).value();
}

// A profile file written next to the shipped ones' DBC so relative paths resolve the same way.
class TempProfile {
 public:
  explicit TempProfile(const std::string& text) {
    path_ = std::filesystem::temp_directory_path() / ("zeus_profile_" + std::to_string(::getpid()) +
                                                      "_" + std::to_string(counter()++) + ".yaml");
    std::ofstream(path_) << text;
  }
  ~TempProfile() { std::filesystem::remove(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  std::filesystem::path path_;
};

// The zeus_dbw profile text with `from` replaced by `to` (to make a broken variant of it), the
// dbc path made absolute so the file works from a temporary directory.
inline std::string zeus_dbw_text_with(const std::string& from, const std::string& to) {
  std::ifstream in(zeus_dbw_yaml());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string rel = "dbc: ../../dbc/zeus_dbw.dbc";
  text.replace(text.find(rel), rel.size(), "dbc: " + (source_dir() / "dbc/zeus_dbw.dbc").string());
  if (!from.empty()) {
    const auto pos = text.find(from);
    if (pos == std::string::npos) throw std::runtime_error("test text not found: " + from);
    text.replace(pos, from.size(), to);
  }
  return text;
}

}  // namespace zeus::vehicle::testing
