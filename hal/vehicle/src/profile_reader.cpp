#include "zeus/vehicle/profile_reader.hpp"

#include <cmath>

namespace zeus::vehicle {

hal::YamlMap read_profile_root(const std::filesystem::path& path) {
  const std::string file = path.string();
  return hal::YamlMap(file, hal::parse_yaml(hal::read_config_file(path), file), "");
}

void fail_at(const std::string& file, const YAML::Node& node, const std::string& key,
             std::string problem) {
  throw hal::ConfigError(hal::place_of(file, node), key, std::move(problem));
}

std::int64_t whole_number(const std::string& file, const YAML::Node& node, const std::string& key) {
  // Beyond 2^53 a double no longer holds every integer.
  constexpr double kMaxExact = 9.0e15;
  double value = 0.0;
  bool ok = node.IsScalar();
  if (ok) {
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok || !std::isfinite(value) || value != std::floor(value) || std::abs(value) > kMaxExact) {
    throw hal::ConfigError(hal::place_of(file, node), key, "expected an integer",
                           hal::value_of(node));
  }
  return static_cast<std::int64_t>(value);
}

bool whole_number(hal::YamlMap& map, std::string_view key, std::int64_t& out) {
  const YAML::Node node = map.child(key);
  if (!map.given(node, key)) return false;
  out = whole_number(map.file(), node, map.key_path(key));
  return true;
}

}  // namespace zeus::vehicle
