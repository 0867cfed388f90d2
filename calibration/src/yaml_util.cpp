#include "yaml_util.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#include "zeus/calibration/error.hpp"

namespace zeus::calibration::yaml {

YAML::Node load_text(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}:{}: not valid YAML: {}", source, e.mark.line + 1,
                                 e.mark.column + 1, e.msg));
  }
}

YAML::Node load_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  return load_text(text.str(), path.string());
}

void fail(const std::string& source, const YAML::Node& node, const std::string& key,
          const std::string& problem) {
  const auto mark = node.Mark();
  if (mark.is_null()) throw InputError(fmt::format("{}: {}: {}", source, key, problem));
  throw InputError(
      fmt::format("{}:{}:{}: {}: {}", source, mark.line + 1, mark.column + 1, key, problem));
}

void require_keys_known(const std::string& source, const YAML::Node& map,
                        std::initializer_list<const char*> known) {
  if (!map.IsMap()) fail(source, map, "(document)", "expected a mapping");
  for (const auto& entry : map) {
    const auto key = entry.first.as<std::string>();
    const bool ok =
        std::any_of(known.begin(), known.end(), [&](const char* k) { return key == k; });
    if (!ok) fail(source, entry.first, key, "unknown key");
  }
}

const YAML::Node require(const std::string& source, const YAML::Node& map, const char* key) {
  const YAML::Node node = map[key];
  if (!node) fail(source, map, key, "missing");
  return node;
}

double as_double(const std::string& source, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) fail(source, node, key, "expected a number");
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    fail(source, node, key, fmt::format("expected a number ({})", node.Scalar()));
  }
}

int as_int(const std::string& source, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) fail(source, node, key, "expected an integer");
  try {
    return node.as<int>();
  } catch (const YAML::Exception&) {
    fail(source, node, key, fmt::format("expected an integer ({})", node.Scalar()));
  }
}

std::string as_string(const std::string& source, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) fail(source, node, key, "expected a string");
  return node.Scalar();
}

std::vector<double> as_doubles(const std::string& source, const YAML::Node& node,
                               const std::string& key, std::size_t expected_size) {
  if (!node.IsSequence()) fail(source, node, key, "expected a list of numbers");
  std::vector<double> values;
  for (std::size_t i = 0; i < node.size(); ++i) {
    values.push_back(as_double(source, node[i], fmt::format("{}[{}]", key, i)));
  }
  if (expected_size != 0 && values.size() != expected_size) {
    fail(source, node, key,
         fmt::format("expected {} numbers, found {}", expected_size, values.size()));
  }
  return values;
}

}  // namespace zeus::calibration::yaml
