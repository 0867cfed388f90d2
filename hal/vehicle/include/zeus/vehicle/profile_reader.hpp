// What the two loaders of one profile file share (this library's, for the car's side, and the
// daemon's, for the safety core's sections) on top of the one strict YAML reader
// (zeus/hal/yaml_reader.hpp): the file's root, the profile's own integers, and the conversion
// of its ConfigError into the Result error load_profile returns.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "zeus/dbc/result.hpp"
#include "zeus/hal/config_error.hpp"
#include "zeus/hal/yaml_reader.hpp"

namespace zeus::vehicle {

// The file's root mapping; a missing file, a syntax error or a root that is no mapping is a
// ConfigError at its place.
hal::YamlMap read_profile_root(const std::filesystem::path& path);

// A ConfigError at `node` without its value: for a key that is wrong (an unknown message or
// signal) or a mapping that is incomplete as a whole.
[[noreturn]] void fail_at(const std::string& file, const YAML::Node& node, const std::string& key,
                          std::string problem);

// A whole number written either way ("10" or "10.0", as profiles always could); anything else
// is "expected an integer (value)".
std::int64_t whole_number(const std::string& file, const YAML::Node& node, const std::string& key);
// The same for a key of `map`; false (and `out` untouched) when absent or null.
bool whole_number(hal::YamlMap& map, std::string_view key, std::int64_t& out);

// Runs a loader's body, its ConfigError (and yaml-cpp's, with their mark) as a Result error.
template <class T, class Body>
dbc::Result<T> load_or_error(const std::filesystem::path& path, Body&& body) {
  try {
    return body();
  } catch (const hal::ConfigError& e) {
    return dbc::Error{e.what()};
  } catch (const YAML::Exception& e) {
    return dbc::Error{
        hal::ConfigError({path.string(), e.mark.line + 1, e.mark.column + 1}, "", e.msg).what()};
  }
}

}  // namespace zeus::vehicle
