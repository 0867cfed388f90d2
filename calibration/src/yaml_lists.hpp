// What the calibration files need on top of the strict YAML reader (zeus/hal/yaml_reader.hpp):
// a document from text, and lists of numbers of a given length.
#pragma once

#include <fmt/format.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "zeus/hal/yaml_reader.hpp"

namespace zeus::calibration {

inline hal::YamlMap yaml_document(const std::string& text, const std::string& source) {
  return hal::YamlMap(source, hal::parse_yaml(text, source), "");
}

inline std::vector<double> yaml_numbers(const hal::YamlList& list, std::size_t count = 0) {
  if (count != 0 && list.size() != count) {
    list.fail(fmt::format("expected {} numbers, found {}", count, list.size()));
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < list.size(); ++i) values.push_back(list.number(i));
  return values;
}

// The list of numbers under `key`, nullopt when absent; `count` > 0 asks for that many.
inline std::optional<std::vector<double>> yaml_numbers(hal::YamlMap& map, std::string_view key,
                                                       std::size_t count = 0) {
  const auto list = map.list(key);
  if (!list) return std::nullopt;
  return yaml_numbers(*list, count);
}

// The same, required.
inline std::vector<double> yaml_required_numbers(hal::YamlMap& map, std::string_view key,
                                                 std::size_t count = 0) {
  map.require(key);
  return *yaml_numbers(map, key, count);
}

}  // namespace zeus::calibration
