#include "zeus/daemon/config.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

namespace zeus::daemon {

const char* to_string(DriverKind kind) {
  switch (kind) {
    case DriverKind::kGnss:
      return "gnss";
    case DriverKind::kLidar:
      return "lidar";
    case DriverKind::kCamera:
      return "camera";
  }
  return "?";
}

namespace {

// Builds "file:line:col: key 'a.b': message" from a node's mark (yaml-cpp marks are 0-based).
std::string located(const std::filesystem::path& file, const YAML::Node& node,
                    const std::string& key, const std::string& message) {
  const YAML::Mark mark = node.Mark();
  const std::string where = file.empty() ? std::string("<config>") : file.string();
  if (mark.line < 0) return fmt::format("{}: key '{}': {}", where, key, message);
  return fmt::format("{}:{}:{}: key '{}': {}", where, mark.line + 1, mark.column + 1, key, message);
}

std::string scalar_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) return "<sequence>";
  if (node.IsMap()) return "<map>";
  return "<null>";
}

// Reads one YAML mapping, remembers which keys were consumed and rejects the rest: a typo in a
// safety daemon's config must not silently fall back to a default.
class MapReader {
 public:
  MapReader(const std::filesystem::path& file, const YAML::Node& node, std::string prefix)
      : file_(file), node_(node), prefix_(std::move(prefix)) {
    if (!node_.IsMap()) {
      throw ConfigError(located(file_, node_, prefix_.empty() ? "<root>" : prefix_,
                                fmt::format("expected a mapping, got '{}'", scalar_text(node_))));
    }
  }

  std::string key_path(const std::string& key) const {
    return prefix_.empty() ? key : prefix_ + "." + key;
  }

  // Returns the child node or an undefined node; marks the key as known either way.
  YAML::Node child(const std::string& key) {
    known_.insert(key);
    return node_[key];
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& msg) {
    throw ConfigError(located(file_, at, key_path(key), msg));
  }

  void number(const std::string& key, double& out, double min, double max) {
    const YAML::Node value = child(key);
    if (!value.IsDefined() || value.IsNull()) return;
    double parsed = 0.0;
    try {
      parsed = value.as<double>();
    } catch (const YAML::Exception&) {
      fail(value, key, fmt::format("value '{}' is not a number", scalar_text(value)));
    }
    if (!std::isfinite(parsed) || parsed < min || parsed > max) {
      fail(value, key, fmt::format("value '{}' is outside [{}, {}]", scalar_text(value), min, max));
    }
    out = parsed;
  }

  void count(const std::string& key, std::uint32_t& out, std::uint32_t min, std::uint32_t max) {
    const YAML::Node value = child(key);
    if (!value.IsDefined() || value.IsNull()) return;
    long long parsed = 0;
    try {
      parsed = value.as<long long>();
    } catch (const YAML::Exception&) {
      fail(value, key, fmt::format("value '{}' is not an integer", scalar_text(value)));
    }
    if (parsed < min || parsed > max) {
      fail(value, key, fmt::format("value '{}' is outside [{}, {}]", scalar_text(value), min, max));
    }
    out = static_cast<std::uint32_t>(parsed);
  }

  void integer(const std::string& key, int& out, int min, int max) {
    std::uint32_t value = static_cast<std::uint32_t>(out);
    count(key, value, static_cast<std::uint32_t>(min), static_cast<std::uint32_t>(max));
    out = static_cast<int>(value);
  }

  // A list of exactly three numbers, e.g. [lat, lon, alt]; each bounded by [min[i], max[i]].
  void triple(const std::string& key, std::optional<std::array<double, 3>>& out,
              const std::array<double, 3>& min, const std::array<double, 3>& max) {
    const YAML::Node value = child(key);
    if (!value.IsDefined() || value.IsNull()) return;
    if (!value.IsSequence() || value.size() != 3) {
      fail(value, key, fmt::format("value '{}' is not a list of 3 numbers", scalar_text(value)));
    }
    std::array<double, 3> parsed{};
    for (std::size_t i = 0; i < 3; ++i) {
      try {
        parsed[i] = value[i].as<double>();
      } catch (const YAML::Exception&) {
        fail(value[i], key, fmt::format("value '{}' is not a number", scalar_text(value[i])));
      }
      if (!std::isfinite(parsed[i]) || parsed[i] < min[i] || parsed[i] > max[i]) {
        fail(value[i], key,
             fmt::format("value '{}' is outside [{}, {}]", scalar_text(value[i]), min[i], max[i]));
      }
    }
    out = parsed;
  }

  void flag(const std::string& key, bool& out) {
    const YAML::Node value = child(key);
    if (!value.IsDefined() || value.IsNull()) return;
    try {
      out = value.as<bool>();
    } catch (const YAML::Exception&) {
      fail(value, key, fmt::format("value '{}' is not true/false", scalar_text(value)));
    }
  }

  void text(const std::string& key, std::string& out, const std::set<std::string>& allowed = {}) {
    const YAML::Node value = child(key);
    if (!value.IsDefined() || value.IsNull()) return;
    if (!value.IsScalar()) {
      fail(value, key, fmt::format("value '{}' is not a string", scalar_text(value)));
    }
    if (!allowed.empty() && allowed.count(value.Scalar()) == 0) {
      std::string choices;
      for (const auto& a : allowed) choices += (choices.empty() ? "" : "|") + a;
      fail(value, key, fmt::format("value '{}' is not one of {}", value.Scalar(), choices));
    }
    out = value.Scalar();
  }

  // Paths are relative to the config file's directory so a config and its profile travel
  // together.
  void path(const std::string& key, std::filesystem::path& out) {
    std::string raw;
    text(key, raw);
    if (raw.empty()) return;
    std::filesystem::path p(raw);
    if (p.is_relative() && !file_.empty()) p = file_.parent_path() / p;
    out = p.lexically_normal();
  }

  void finish() const {
    for (const auto& entry : node_) {
      const std::string key = entry.first.as<std::string>();
      if (known_.count(key) == 0) {
        std::string choices;
        for (const auto& k : known_) choices += (choices.empty() ? "" : ", ") + k;
        throw ConfigError(located(file_, entry.first, key_path(key),
                                  fmt::format("unknown key (known here: {})", choices)));
      }
    }
  }

  const std::filesystem::path& file() const { return file_; }

 private:
  const std::filesystem::path& file_;
  YAML::Node node_;
  std::string prefix_;
  std::set<std::string> known_;
};

DriverKind parse_kind(const std::string& text) {
  if (text == "gnss") return DriverKind::kGnss;
  if (text == "lidar") return DriverKind::kLidar;
  return DriverKind::kCamera;
}

void read_gnss(MapReader& item, GnssOptions& gnss) {
  item.text("protocol", gnss.protocol, {"auto", "nmea", "oem7"});
  item.triple("origin", gnss.origin, {-90.0, -180.0, -1000.0}, {90.0, 180.0, 20000.0});
  std::optional<std::array<double, 3>> bias;
  item.triple("bias_enu_m", bias, {-100.0, -100.0, -100.0}, {100.0, 100.0, 100.0});
  if (bias) {
    if (!gnss.origin) {
      item.fail(item.child("bias_enu_m"), "bias_enu_m",
                "needs 'origin' (the bias is removed in the local frame around it)");
    }
    gnss.bias_enu_m = *bias;
  }
}

void read_lidar(MapReader& item, LidarOptions& lidar) {
  item.text("model", lidar.model, {"auto", "vlp16", "vlp32c", "hdl32e", "hdl64e_s2", "hdl64e_s3"});
  item.path("calibration", lidar.calibration);
  item.text("return_mode", lidar.return_mode, {"all", "strongest", "last"});
  item.number("cut_azimuth_deg", lidar.cut_azimuth_deg, 0.0, 359.99);
  if (!lidar.calibration.empty() && !std::filesystem::is_regular_file(lidar.calibration)) {
    item.fail(item.child("calibration"), "calibration",
              fmt::format("value '{}' is not a readable file", lidar.calibration.string()));
  }
}

void read_camera(MapReader& item, CameraOptions& camera) {
  item.integer("width", camera.width, 0, 8192);
  item.integer("height", camera.height, 0, 8192);
  item.number("rate_hz", camera.rate_hz, 0.0, 1000.0);
  item.text("pixel_format", camera.pixel_format);
  item.text("encoding", camera.encoding, {"rgb8", "bgr8"});
  item.flag("raw", camera.raw);
  item.flag("jpeg", camera.jpeg);
  item.integer("jpeg_quality", camera.jpeg_quality, 1, 100);
  if (!camera.pixel_format.empty() && camera.pixel_format.size() != 4) {
    item.fail(item.child("pixel_format"), "pixel_format",
              fmt::format("value '{}' is not a 4-letter FOURCC", camera.pixel_format));
  }
  if (!camera.raw && !camera.jpeg) {
    item.fail(item.child("raw"), "raw", "value 'false' with jpeg false publishes nothing");
  }
}

void read_drivers(MapReader& parent, DaemonConfig& config) {
  const YAML::Node list = parent.child("drivers");
  if (!list.IsDefined() || list.IsNull()) return;
  if (!list.IsSequence()) parent.fail(list, "drivers", "expected a list of drivers");
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    MapReader item(parent.file(), list[i], fmt::format("drivers[{}]", i));
    DriverConfig driver;
    std::string kind;
    std::string reaction = "warn";
    item.text("name", driver.name);
    item.text("kind", kind, {"gnss", "lidar", "camera"});
    item.text("uri", driver.uri);
    item.number("expected_rate_hz", driver.expected_rate_hz, 0.01, 10000.0);
    item.text("reaction", reaction);
    item.text("frame_id", driver.frame_id);
    // Only the keys of the driver's own kind are known, so a camera key on a LIDAR is an error.
    if (kind == "gnss") read_gnss(item, driver.gnss);
    if (kind == "lidar") read_lidar(item, driver.lidar);
    if (kind == "camera") read_camera(item, driver.camera);
    item.finish();
    if (driver.name.empty()) item.fail(list[i], "name", "missing (every driver needs a name)");
    if (kind.empty()) item.fail(list[i], "kind", "missing (gnss|lidar|camera)");
    if (driver.uri.empty()) item.fail(list[i], "uri", "missing (the hal backend URI)");
    if (driver.expected_rate_hz <= 0.0) {
      item.fail(list[i], "expected_rate_hz", "missing (health needs the expected rate)");
    }
    if (!names.insert(driver.name).second) {
      item.fail(list[i]["name"], "name", fmt::format("value '{}' is used twice", driver.name));
    }
    driver.kind = parse_kind(kind);
    const auto parsed_reaction = safety::parse_health_reaction(reaction);
    if (!parsed_reaction) {
      std::string choices;
      for (const auto r : {HealthReaction::kIgnore, HealthReaction::kWarn, HealthReaction::kSlow,
                           HealthReaction::kSafeStop}) {
        choices += (choices.empty() ? "" : "|") + std::string(safety::to_string(r));
      }
      item.fail(list[i]["reaction"], "reaction",
                fmt::format("value '{}' is not one of {}", reaction, choices));
    }
    driver.reaction = *parsed_reaction;
    if (driver.frame_id.empty()) driver.frame_id = driver.name;
    config.drivers.push_back(std::move(driver));
  }
}

}  // namespace

DaemonConfig parse_config(std::string_view yaml_text, const std::filesystem::path& source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}:{}:{}: YAML syntax error: {}", source.string(),
                                  e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  DaemonConfig config;
  config.source = source;
  if (root.IsNull()) {
    throw ConfigError(
        fmt::format("{}: empty config (at least vehicle.profile is required)", source.string()));
  }
  MapReader top(source, root, "");

  if (const YAML::Node node = top.child("vehicle"); node.IsDefined()) {
    MapReader vehicle(source, node, "vehicle");
    vehicle.path("profile", config.profile);
    vehicle.path("dbc", config.dbc);
    vehicle.finish();
  }
  if (const YAML::Node node = top.child("can"); node.IsDefined()) {
    MapReader can(source, node, "can");
    can.text("bus", config.bus_uri);
    can.finish();
    if (config.bus_uri.find(':') == std::string::npos) {
      can.fail(node["bus"], "bus",
               fmt::format("value '{}' is not a bus URI (vbus:NAME or socketcan:IFACE)",
                           config.bus_uri));
    }
  }
  if (const YAML::Node node = top.child("control"); node.IsDefined()) {
    MapReader control(source, node, "control");
    control.number("rate_hz", config.control_rate_hz, 10.0, 1000.0);
    control.number("status_period_s", config.status_period_s, 0.05, 3600.0);
    control.number("shutdown_timeout_s", config.shutdown_timeout_s, 0.0, 600.0);
    control.count("overrun_streak_unhealthy", config.overrun_streak_unhealthy, 1, 100000);
    control.count("realtime_priority", config.realtime_priority, 0, 99);
    control.finish();
  }
  if (const YAML::Node node = top.child("health"); node.IsDefined()) {
    MapReader health(source, node, "health");
    health.number("driver_stall_timeout_s", config.driver_stall_timeout_s, 0.01, 60.0);
    health.finish();
  }
  read_drivers(top, config);
  if (const YAML::Node node = top.child("link"); node.IsDefined()) {
    MapReader link(source, node, "link");
    link.flag("enabled", config.link.enabled);
    link.count("domain_id", config.link.domain_id, 0, 232);  // DDS spec's usable domain range
    link.number("max_command_age_s", config.link.max_command_age_s, 0.001, 10.0);
    link.text("stop_socket", config.link.stop_socket);
    link.finish();
    if (!config.link.stop_socket.empty() && config.link.stop_socket != "auto") {
      const std::filesystem::path socket(config.link.stop_socket);
      if (socket.is_relative() && !source.empty()) {
        config.link.stop_socket = (source.parent_path() / socket).string();
      }
    }
  }
  if (const YAML::Node node = top.child("recording"); node.IsDefined()) {
    MapReader recording(source, node, "recording");
    recording.path("path", config.recording.path);
    recording.path("directory", config.recording.directory);
    recording.finish();
  }
  if (const YAML::Node node = top.child("log"); node.IsDefined()) {
    MapReader log(source, node, "log");
    log.text("level", config.log.level,
             {"trace", "debug", "info", "warn", "error", "critical", "off"});
    log.text("format", config.log.format, {"text", "json"});
    log.finish();
  }
  top.finish();
  if (config.profile.empty()) {
    throw ConfigError(fmt::format(
        "{}: key 'vehicle.profile': missing (path to the vehicle profile YAML)", source.string()));
  }
  return config;
}

DaemonConfig load_config(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) {
    throw ConfigError(fmt::format("{}: cannot open config file", path.string()));
  }
  std::stringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), path);
}

}  // namespace zeus::daemon
