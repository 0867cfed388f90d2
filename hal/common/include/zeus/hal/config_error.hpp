// The error of configuration and start-up: what is wrong, where (file, line, column), under
// which key (the dotted path as the user wrote it, `drivers[0].origin[1]`) and with which value.
// what() is `file:line:col: key: problem (value)`, leaving out the parts that are not known:
//   /etc/zeus/zeusd.yaml:3:12: control.rate_hz: expected a number (fast)
//   cal.yaml:3:3: lasers[1].vert_correction: missing
//   /etc/zeus/zeusd.yaml: cannot open file
// It is the one base of configuration and start-up errors: loaders and the start-up/I/O errors
// of the drivers and daemons (io::IoError, can::BusError, daemon::StartupError...) derive from
// it, so callers can catch every such error as one type and still read its parts; an error with
// no file or key is just its problem text.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace zeus::hal {

// Where in a configuration file: 1-based line and column, 0 = not known.
struct ConfigPlace {
  std::string file;
  int line = 0;
  int column = 0;
};

class ConfigError : public std::runtime_error {
 public:
  ConfigError(ConfigPlace place, std::string key, std::string problem,
              std::optional<std::string> value = std::nullopt)
      : std::runtime_error(format(place, key, problem, value)),
        place_(std::move(place)),
        key_(std::move(key)),
        problem_(std::move(problem)),
        value_(std::move(value)) {}
  // A start-up or I/O failure with no file place or key: what() is `problem` as given.
  explicit ConfigError(const std::string& problem) : ConfigError(ConfigPlace{}, "", problem) {}

  const ConfigPlace& place() const { return place_; }
  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }
  const std::optional<std::string>& value() const { return value_; }

  static std::string format(const ConfigPlace& place, const std::string& key,
                            const std::string& problem, const std::optional<std::string>& value) {
    std::string out;
    if (!place.file.empty() || place.line > 0) {
      out = place.file.empty() ? "<config>" : place.file;
      if (place.line > 0) {
        out += ":" + std::to_string(place.line);
        if (place.column > 0) out += ":" + std::to_string(place.column);
      }
      out += ": ";
    }
    if (!key.empty()) out += key + ": ";
    out += problem;
    if (value) out += " (" + *value + ")";
    return out;
  }

 private:
  ConfigPlace place_;
  std::string key_;
  std::string problem_;
  std::optional<std::string> value_;
};

}  // namespace zeus::hal
