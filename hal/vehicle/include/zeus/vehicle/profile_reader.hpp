// The strict reading of a profile's YAML, shared by the two loaders of one file (this library's,
// for the car's side, and the daemon's, for the safety core's sections): typed scalars, unknown
// keys refused, and every error thrown as ProfileError "file:line:col: key: problem".
#pragma once

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>

#include "zeus/dbc/result.hpp"

namespace zeus::vehicle {

// Thrown inside the loaders only; their load_profile turns it into a Result error.
struct ProfileError {
  std::string message;
};

class ProfileReader {
 public:
  explicit ProfileReader(std::filesystem::path path) : path_(std::move(path)) {}

  const std::filesystem::path& path() const { return path_; }

  // The file's root mapping; syntax errors carry their line and column.
  YAML::Node load_root() const {
    YAML::Node root;
    try {
      root = YAML::LoadFile(path_.string());
    } catch (const YAML::BadFile&) {
      throw ProfileError{fmt::format("{}: cannot read the profile file", path_.string())};
    } catch (const YAML::ParserException& e) {
      throw ProfileError{
          fmt::format("{}:{}:{}: {}", path_.string(), e.mark.line + 1, e.mark.column + 1, e.msg)};
    }
    if (!root.IsMap()) {
      throw ProfileError{fmt::format("{}: expected a YAML mapping", path_.string())};
    }
    return root;
  }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& problem) const {
    const auto mark = node.Mark();
    if (mark.is_null()) {
      throw ProfileError{fmt::format("{}: {}: {}", path_.string(), key, problem)};
    }
    throw ProfileError{fmt::format("{}:{}:{}: {}: {}", path_.string(), mark.line + 1,
                                   mark.column + 1, key, problem)};
  }

  static std::string text(const YAML::Node& node) {
    if (node.IsScalar()) return node.Scalar();
    YAML::Emitter out;
    out << YAML::Flow << node;
    return out.c_str();
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, fmt::format("expected a number, found {}", text(node)));
    try {
      const double v = node.as<double>();
      if (!std::isfinite(v)) fail(node, key, fmt::format("not a finite number ({})", text(node)));
      return v;
    } catch (const YAML::Exception&) {
      fail(node, key, fmt::format("expected a number, found '{}'", node.Scalar()));
    }
  }

  std::int64_t integer(const YAML::Node& node, const std::string& key) const {
    const double v = number(node, key);
    if (v != std::floor(v) || std::abs(v) > 9.0e15) {
      fail(node, key, fmt::format("expected an integer, found {}", text(node)));
    }
    return static_cast<std::int64_t>(v);
  }

  bool boolean(const YAML::Node& node, const std::string& key) const {
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(node, key, fmt::format("expected true or false, found '{}'", text(node)));
    }
  }

  std::string string(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar() || node.Scalar().empty()) {
      fail(node, key, fmt::format("expected a non-empty string, found '{}'", text(node)));
    }
    return node.Scalar();
  }

  void require_map(const YAML::Node& node, const std::string& key) const {
    if (!node.IsMap()) fail(node, key, fmt::format("expected a mapping, found '{}'", text(node)));
  }

  // Unknown keys are errors: a typo must never fall back to a default on a car.
  template <class Names>
  void only_keys(const YAML::Node& node, const std::string& key, const Names& allowed) const {
    for (const auto& kv : node) {
      const auto name = kv.first.Scalar();
      if (std::find(std::begin(allowed), std::end(allowed), name) == std::end(allowed)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(kv.first, key.empty() ? name : key + "." + name,
             fmt::format("unknown key (allowed: {})", list));
      }
    }
  }
  void only_keys(const YAML::Node& node, const std::string& key,
                 std::initializer_list<std::string_view> allowed) const {
    only_keys<std::initializer_list<std::string_view>>(node, key, allowed);
  }

 private:
  std::filesystem::path path_;
};

// Runs a loader's body, its errors (and yaml-cpp's, with their mark) as a Result error.
template <class T, class Body>
dbc::Result<T> load_or_error(const std::filesystem::path& path, Body&& body) {
  try {
    return body();
  } catch (const ProfileError& e) {
    return dbc::Error{e.message};
  } catch (const YAML::Exception& e) {
    return dbc::Error{
        fmt::format("{}:{}:{}: {}", path.string(), e.mark.line + 1, e.mark.column + 1, e.msg)};
  }
}

}  // namespace zeus::vehicle
