// Strict reading of small YAML documents: every key is known, every value has its type, and
// every error names file:line:col and the key.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

namespace zeus::calibration::yaml {

YAML::Node load_file(const std::filesystem::path& path);
YAML::Node load_text(const std::string& text, const std::string& source);

// "source:line:col: key: problem".
[[noreturn]] void fail(const std::string& source, const YAML::Node& node, const std::string& key,
                       const std::string& problem);
void require_keys_known(const std::string& source, const YAML::Node& map,
                        std::initializer_list<const char*> known);
const YAML::Node require(const std::string& source, const YAML::Node& map, const char* key);
double as_double(const std::string& source, const YAML::Node& node, const std::string& key);
int as_int(const std::string& source, const YAML::Node& node, const std::string& key);
std::string as_string(const std::string& source, const YAML::Node& node, const std::string& key);
std::vector<double> as_doubles(const std::string& source, const YAML::Node& node,
                               const std::string& key, std::size_t expected_size = 0);

}  // namespace zeus::calibration::yaml
