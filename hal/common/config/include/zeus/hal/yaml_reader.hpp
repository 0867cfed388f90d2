// The one strict YAML reader every configuration loader uses (zeusd's config, LIDAR
// calibration, vehicle profiles). A mapping is read key by key; finish() then rejects every key
// that was not read, naming it and listing the allowed ones, so a typo never falls back to a
// default silently. Every error is a ConfigError at the value's file:line:col, naming the
// dotted key as the user wrote it and the value:
//   zeusd.yaml:3:12: control.rate_hz: expected a number (fast)
//   zeusd.yaml:4:3: control.ratehz: unknown key; allowed: rate_hz, status_period_s
// A read leaves `out` alone and returns false when the key is absent or null.
#pragma once

#include <yaml-cpp/yaml.h>

#include <concepts>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <type_traits>

#include "zeus/hal/config_error.hpp"

namespace zeus::hal {

// Parses YAML text; a syntax error is a ConfigError at its place. `file` names the text in
// errors.
YAML::Node parse_yaml(std::string_view text, const std::string& file);
// The whole file; "<path>: cannot open file" when it cannot be read.
std::string read_config_file(const std::filesystem::path& path);

class YamlList;

class YamlMap {
 public:
  // `key` is the dotted path of this mapping ("" for the document's root). Throws unless
  // `node` is a mapping.
  YamlMap(std::string file, const YAML::Node& node, std::string key);

  const std::string& file() const { return file_; }
  const YAML::Node& node() const { return node_; }
  // "control.rate_hz" for key "rate_hz" in mapping "control".
  std::string key_path(std::string_view key) const;

  // The child node (undefined when absent); the key counts as read either way.
  YAML::Node child(std::string_view key);
  // Present (and so read). A present key with no value is an error when it is read.
  bool has(std::string_view key);
  // Whether `value` (this map's child `key`) was given: false when absent; `key:` with nothing
  // after it throws, so a value the user meant to write never silently becomes the default.
  bool given(const YAML::Node& value, std::string_view key) const;

  bool number(std::string_view key, double& out,
              double min = -std::numeric_limits<double>::infinity(),
              double max = std::numeric_limits<double>::infinity());
  template <std::integral T>
  bool integer(std::string_view key, T& out,
               std::type_identity_t<T> min = std::numeric_limits<T>::min(),
               std::type_identity_t<T> max = std::numeric_limits<T>::max()) {
    std::int64_t value = 0;
    if (!integer64(key, value, static_cast<std::int64_t>(min), static_cast<std::int64_t>(max)))
      return false;
    out = static_cast<T>(value);
    return true;
  }
  bool flag(std::string_view key, bool& out);
  // A string; when `allowed` is not empty, one of them.
  bool text(std::string_view key, std::string& out,
            std::initializer_list<std::string_view> allowed = {});
  // A path, relative ones taken from the file's directory (a config travels with its files).
  bool path(std::string_view key, std::filesystem::path& out);

  // A child mapping, nullopt when absent; `key:` with no value is an error, as a scalar is.
  std::optional<YamlMap> map(std::string_view key);
  // A child list, nullopt when absent; `key:` with no value is an error.
  std::optional<YamlList> list(std::string_view key);

  // A ConfigError for `key`: at its value (with the value when it is a scalar) when present,
  // else at this mapping.
  [[noreturn]] void fail(std::string_view key, std::string problem) const;
  // "missing" (with why, when given) unless the key is present.
  void require(std::string_view key, std::string_view why = {});
  // Rejects every key not read: "unknown key; allowed: ...". Keys given twice and keys that
  // are not strings are errors too.
  void finish() const;

 private:
  bool integer64(std::string_view key, std::int64_t& out, std::int64_t min, std::int64_t max);

  std::string file_;
  YAML::Node node_;
  std::string key_;
  std::set<std::string, std::less<>> read_;
};

// A YAML sequence whose items are addressed `key[i]`.
class YamlList {
 public:
  YamlList(std::string file, const YAML::Node& node, std::string key);  // throws unless a list

  std::size_t size() const { return node_.size(); }
  const YAML::Node& node() const { return node_; }
  std::string key_path(std::size_t i) const;
  YamlMap map(std::size_t i) const;
  double number(std::size_t i, double min = -std::numeric_limits<double>::infinity(),
                double max = std::numeric_limits<double>::infinity()) const;
  [[noreturn]] void fail(std::size_t i, std::string problem) const;
  [[noreturn]] void fail(std::string problem) const;  // about the list as a whole

 private:
  std::string file_;
  YAML::Node node_;
  std::string key_;
};

// The place of a node in `file` (yaml-cpp's marks are 0-based; ours are 1-based).
ConfigPlace place_of(const std::string& file, const YAML::Node& node);
// A node's text for an error message: a scalar as written, a list or map as (short) flow text,
// nullopt for an absent or null node.
std::optional<std::string> value_of(const YAML::Node& node);

}  // namespace zeus::hal
