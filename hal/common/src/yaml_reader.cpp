#include "zeus/hal/yaml_reader.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace zeus::hal {
namespace {

[[noreturn]] void fail_at(const std::string& file, const YAML::Node& node, const std::string& key,
                          std::string problem) {
  throw ConfigError(place_of(file, node), key, std::move(problem), value_of(node));
}

std::string range_text(double min, double max) {
  if (std::isinf(min) && std::isinf(max)) return "";
  if (std::isinf(min)) return fmt::format("above the maximum {}", max);
  if (std::isinf(max)) return fmt::format("below the minimum {}", min);
  return fmt::format("outside [{}, {}]", min, max);
}

double read_number(const std::string& file, const YAML::Node& node, const std::string& key,
                   double min, double max) {
  double parsed = 0.0;
  if (!node.IsScalar()) fail_at(file, node, key, "expected a number");
  try {
    parsed = node.as<double>();
  } catch (const YAML::Exception&) {
    fail_at(file, node, key, "expected a number");
  }
  if (!std::isfinite(parsed)) fail_at(file, node, key, "not a finite number");
  if (parsed < min || parsed > max) fail_at(file, node, key, range_text(min, max));
  return parsed;
}

// A node keeps the block style it was written in; an error message wants one line.
void set_flow_style(YAML::Node node) {
  if (node.IsScalar()) return;
  node.SetStyle(YAML::EmitterStyle::Flow);
  if (node.IsSequence()) {
    for (YAML::Node item : node) set_flow_style(item);
  } else if (node.IsMap()) {
    for (auto entry : node) set_flow_style(entry.second);
  }
}

}  // namespace

ConfigPlace place_of(const std::string& file, const YAML::Node& node) {
  if (!node.IsDefined()) return {file, 0, 0};
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return {file, 0, 0};
  return {file, mark.line + 1, mark.column + 1};
}

std::optional<std::string> value_of(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return std::nullopt;
  if (node.IsScalar()) return node.Scalar();
  // A list or map as flow text, cut short: an error quotes the value, not a whole document.
  constexpr std::size_t kMaxChars = 60;
  YAML::Node flow = YAML::Clone(node);
  set_flow_style(flow);
  YAML::Emitter out;
  out << flow;
  std::string text = out.c_str();
  if (text.size() > kMaxChars) text = text.substr(0, kMaxChars - 3) + "...";
  return text;
}

YAML::Node parse_yaml(std::string_view text, const std::string& file) {
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw ConfigError({file, e.mark.line + 1, e.mark.column + 1}, "",
                      "YAML syntax error: " + e.msg);
  }
}

std::string read_config_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError({path.string()}, "", "cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

YamlMap::YamlMap(std::string file, const YAML::Node& node, std::string key)
    : file_(std::move(file)), node_(node), key_(std::move(key)) {
  if (!node_.IsMap()) fail_at(file_, node_, key_, "expected a mapping");
}

std::string YamlMap::key_path(std::string_view key) const {
  return key_.empty() ? std::string(key) : key_ + "." + std::string(key);
}

YAML::Node YamlMap::child(std::string_view key) {
  read_.emplace(key);
  return node_[std::string(key)];
}

bool YamlMap::has(std::string_view key) {
  return child(key).IsDefined();
}

// A key written with nothing after it is an error, not the default: on a car, a value a user
// meant to give and did not must never silently become the built-in one.
bool YamlMap::given(const YAML::Node& value, std::string_view key) const {
  if (!value.IsDefined()) return false;
  if (!value.IsNull()) return true;
  // yaml-cpp marks an empty value where the next line starts: name the key's own place.
  ConfigPlace at = place_of(file_, node_);
  for (const auto& entry : node_) {
    if (entry.first.IsScalar() && entry.first.Scalar() == key) at = place_of(file_, entry.first);
  }
  throw ConfigError(at, key_path(key), "no value given (write one or remove the key)");
}

bool YamlMap::number(std::string_view key, double& out, double min, double max) {
  const YAML::Node value = child(key);
  if (!given(value, key)) return false;
  out = read_number(file_, value, key_path(key), min, max);
  return true;
}

bool YamlMap::integer64(std::string_view key, std::int64_t& out, std::int64_t min,
                        std::int64_t max) {
  const YAML::Node value = child(key);
  if (!given(value, key)) return false;
  long long parsed = 0;
  if (!value.IsScalar()) fail_at(file_, value, key_path(key), "expected an integer");
  try {
    parsed = value.as<long long>();
  } catch (const YAML::Exception&) {
    fail_at(file_, value, key_path(key), "expected an integer");
  }
  if (parsed < min || parsed > max) {
    fail_at(file_, value, key_path(key), fmt::format("outside [{}, {}]", min, max));
  }
  out = parsed;
  return true;
}

bool YamlMap::flag(std::string_view key, bool& out) {
  const YAML::Node value = child(key);
  if (!given(value, key)) return false;
  if (!value.IsScalar()) fail_at(file_, value, key_path(key), "expected true or false");
  try {
    out = value.as<bool>();
  } catch (const YAML::Exception&) {
    fail_at(file_, value, key_path(key), "expected true or false");
  }
  return true;
}

bool YamlMap::text(std::string_view key, std::string& out,
                   std::initializer_list<std::string_view> allowed) {
  const YAML::Node value = child(key);
  if (!given(value, key)) return false;
  if (!value.IsScalar()) fail_at(file_, value, key_path(key), "expected a string");
  if (allowed.size() > 0) {
    bool found = false;
    std::string choices;
    for (const std::string_view a : allowed) {
      found = found || a == value.Scalar();
      choices += (choices.empty() ? "" : "|") + std::string(a);
    }
    if (!found) fail_at(file_, value, key_path(key), "not one of " + choices);
  }
  out = value.Scalar();
  return true;
}

bool YamlMap::path(std::string_view key, std::filesystem::path& out) {
  std::string raw;
  if (!text(key, raw) || raw.empty()) return false;
  std::filesystem::path p(raw);
  if (p.is_relative() && !file_.empty()) p = std::filesystem::path(file_).parent_path() / p;
  out = p.lexically_normal();
  return true;
}

std::optional<YamlMap> YamlMap::map(std::string_view key) {
  const YAML::Node value = child(key);
  if (!value.IsDefined()) return std::nullopt;  // `key:` with nothing is no mapping either
  return YamlMap(file_, value, key_path(key));
}

std::optional<YamlList> YamlMap::list(std::string_view key) {
  const YAML::Node value = child(key);
  if (!given(value, key)) return std::nullopt;
  return YamlList(file_, value, key_path(key));
}

void YamlMap::fail(std::string_view key, std::string problem) const {
  const YAML::Node value = node_[std::string(key)];
  if (value.IsDefined()) fail_at(file_, value, key_path(key), std::move(problem));
  throw ConfigError(place_of(file_, node_), key_path(key), std::move(problem));
}

void YamlMap::require(std::string_view key, std::string_view why) {
  if (has(key)) return;
  fail(key, why.empty() ? std::string("missing") : "missing (" + std::string(why) + ")");
}

void YamlMap::finish() const {
  std::set<std::string, std::less<>> seen;
  for (const auto& entry : node_) {
    if (!entry.first.IsScalar()) {
      throw ConfigError(place_of(file_, entry.first), key_, "a key is not a string");
    }
    const std::string& key = entry.first.Scalar();
    if (!seen.insert(key).second) {
      throw ConfigError(place_of(file_, entry.first), key_path(key), "given twice");
    }
    if (read_.count(key) != 0) continue;
    std::string allowed;
    for (const auto& k : read_) allowed += (allowed.empty() ? "" : ", ") + k;
    throw ConfigError(place_of(file_, entry.first), key_path(key),
                      allowed.empty() ? std::string("unknown key; none are allowed here")
                                      : "unknown key; allowed: " + allowed);
  }
}

YamlList::YamlList(std::string file, const YAML::Node& node, std::string key)
    : file_(std::move(file)), node_(node), key_(std::move(key)) {
  if (!node_.IsSequence()) fail_at(file_, node_, key_, "expected a list");
}

std::string YamlList::key_path(std::size_t i) const {
  return fmt::format("{}[{}]", key_, i);
}

YamlMap YamlList::map(std::size_t i) const {
  return YamlMap(file_, node_[i], key_path(i));
}

double YamlList::number(std::size_t i, double min, double max) const {
  return read_number(file_, node_[i], key_path(i), min, max);
}

void YamlList::fail(std::size_t i, std::string problem) const {
  fail_at(file_, node_[i], key_path(i), std::move(problem));
}

void YamlList::fail(std::string problem) const {
  throw ConfigError(place_of(file_, node_), key_, std::move(problem));
}

}  // namespace zeus::hal
