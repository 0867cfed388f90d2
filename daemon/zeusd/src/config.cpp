#include "zeus/daemon/config.hpp"

#include <array>
#include <optional>
#include <set>

#include "zeus/daemon/transforms_config.hpp"
#include "zeus/hal/yaml_reader.hpp"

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

using hal::YamlList;
using hal::YamlMap;

// A list of exactly three numbers, e.g. [lat, lon, alt]; each bounded by [min[i], max[i]].
bool read_triple(YamlMap& map, std::string_view key, std::optional<std::array<double, 3>>& out,
                 const std::array<double, 3>& min, const std::array<double, 3>& max) {
  const YAML::Node node = map.child(key);
  if (!map.given(node, key)) return false;
  if (!node.IsSequence() || node.size() != 3) map.fail(key, "expected a list of 3 numbers");
  const YamlList list(map.file(), node, map.key_path(key));
  std::array<double, 3> parsed{};
  for (std::size_t i = 0; i < 3; ++i) parsed[i] = list.number(i, min[i], max[i]);
  out = parsed;
  return true;
}

DriverKind parse_kind(const std::string& text) {
  if (text == "gnss") return DriverKind::kGnss;
  if (text == "lidar") return DriverKind::kLidar;
  return DriverKind::kCamera;
}

void read_gnss(YamlMap& item, GnssOptions& gnss) {
  item.text("protocol", gnss.protocol, {"auto", "nmea", "oem7"});
  read_triple(item, "origin", gnss.origin, {-90.0, -180.0, -1000.0}, {90.0, 180.0, 20000.0});
  std::optional<std::array<double, 3>> bias;
  read_triple(item, "bias_enu_m", bias, {-100.0, -100.0, -100.0}, {100.0, 100.0, 100.0});
  if (bias) {
    if (!gnss.origin) {
      item.fail("bias_enu_m", "needs 'origin' (the bias is removed in the local frame around it)");
    }
    gnss.bias_enu_m = *bias;
  }
}

void read_lidar(YamlMap& item, LidarOptions& lidar) {
  item.text("model", lidar.model, {"auto", "vlp16", "vlp32c", "hdl32e", "hdl64e_s2", "hdl64e_s3"});
  item.path("calibration", lidar.calibration);
  item.text("return_mode", lidar.return_mode, {"all", "strongest", "last"});
  item.number("cut_azimuth_deg", lidar.cut_azimuth_deg, 0.0, 359.99);
  if (!lidar.calibration.empty() && !std::filesystem::is_regular_file(lidar.calibration)) {
    item.fail("calibration", "not a readable file");
  }
}

void read_camera(YamlMap& item, CameraOptions& camera) {
  item.integer("width", camera.width, 0, 8192);
  item.integer("height", camera.height, 0, 8192);
  item.number("rate_hz", camera.rate_hz, 0.0, 1000.0);
  item.text("pixel_format", camera.pixel_format);
  item.text("encoding", camera.encoding, {"rgb8", "bgr8"});
  item.flag("raw", camera.raw);
  item.flag("jpeg", camera.jpeg);
  if (item.has("jpeg_quality")) {
    int quality = 0;
    item.integer("jpeg_quality", quality, 1, 100);
    camera.jpeg_quality = quality;
  }
  if (!camera.pixel_format.empty() && camera.pixel_format.size() != 4) {
    item.fail("pixel_format", "not a 4-letter FOURCC");
  }
  if (!camera.raw && !camera.jpeg) item.fail("raw", "false with jpeg false publishes nothing");
}

void read_drivers(YamlMap& parent, DaemonConfig& config) {
  const std::optional<YamlList> list = parent.list("drivers");
  if (!list) return;
  std::set<std::string> names;
  for (std::size_t i = 0; i < list->size(); ++i) {
    YamlMap item = list->map(i);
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
    if (driver.name.empty()) item.fail("name", "missing (every driver needs a name)");
    if (kind.empty()) item.fail("kind", "missing (gnss|lidar|camera)");
    if (driver.uri.empty()) item.fail("uri", "missing (the hal backend URI)");
    if (driver.expected_rate_hz <= 0.0) {
      item.fail("expected_rate_hz", "missing (health needs the expected rate)");
    }
    if (!names.insert(driver.name).second) item.fail("name", "used twice");
    driver.kind = parse_kind(kind);
    const auto parsed_reaction = safety::parse_health_reaction(reaction);
    if (!parsed_reaction) {
      std::string choices;
      for (const auto r : {HealthReaction::kIgnore, HealthReaction::kWarn, HealthReaction::kSlow,
                           HealthReaction::kSafeStop}) {
        choices += (choices.empty() ? "" : "|") + std::string(safety::to_string(r));
      }
      item.fail("reaction", "not one of " + choices);
    }
    driver.reaction = *parsed_reaction;
    if (driver.frame_id.empty()) driver.frame_id = driver.name;
    config.drivers.push_back(std::move(driver));
  }
}

}  // namespace

DaemonConfig parse_config(std::string_view yaml_text, const std::filesystem::path& source) {
  const YAML::Node root = hal::parse_yaml(yaml_text, source.string());
  DaemonConfig config;
  config.source = source;
  if (root.IsNull()) {
    throw ConfigError({source.string()}, "", "empty config (at least vehicle.profile is required)");
  }
  YamlMap top(source.string(), root, "");

  if (std::optional<YamlMap> vehicle = top.map("vehicle")) {
    vehicle->path("profile", config.profile);
    vehicle->path("dbc", config.dbc);
    vehicle->finish();
  }
  if (std::optional<YamlMap> can = top.map("can")) {
    can->text("bus", config.bus_uri);
    can->finish();
    if (config.bus_uri.find(':') == std::string::npos) {
      can->fail("bus", "not a bus URI; expected vbus:NAME or socketcan:IFACE");
    }
  }
  if (std::optional<YamlMap> control = top.map("control")) {
    control->number("rate_hz", config.control_rate_hz, 10.0, 1000.0);
    control->number("status_period_s", config.status_period_s, 0.05, 3600.0);
    control->number("shutdown_timeout_s", config.shutdown_timeout_s, 0.0, 600.0);
    control->integer("overrun_streak_unhealthy", config.overrun_streak_unhealthy, 1, 100000);
    control->integer("realtime_priority", config.realtime_priority, 0, 99);
    control->finish();
  }
  if (std::optional<YamlMap> health = top.map("health")) {
    health->number("driver_stall_timeout_s", config.driver_stall_timeout_s, 0.01, 60.0);
    health->finish();
  }
  read_drivers(top, config);
  config.transforms = read_transforms(top);
  if (std::optional<YamlMap> link = top.map("link")) {
    link->flag("enabled", config.link.enabled);
    link->integer("domain_id", config.link.domain_id, 0, 232);  // DDS spec's usable domain range
    link->number("max_command_age_s", config.link.max_command_age_s, 0.001, 10.0);
    link->text("stop_socket", config.link.stop_socket);
    link->path("identity", config.link.identity);
    link->flag("unsecured_anyone_may_command", config.link.unsecured_anyone_may_command);
    link->finish();
    if (!config.link.stop_socket.empty() && config.link.stop_socket != "auto") {
      const std::filesystem::path socket(config.link.stop_socket);
      if (socket.is_relative() && !source.empty()) {
        config.link.stop_socket = (source.parent_path() / socket).string();
      }
    }
  }
  if (std::optional<YamlMap> recording = top.map("recording")) {
    recording->path("path", config.recording.path);
    recording->path("directory", config.recording.directory);
    recording->finish();
  }
  if (std::optional<YamlMap> log = top.map("log")) {
    log->text("level", config.log.level,
              {"trace", "debug", "info", "warn", "error", "critical", "off"});
    log->text("format", config.log.format, {"text", "json"});
    log->finish();
  }
  top.finish();
  if (!config.link.identity.empty() && config.link.unsecured_anyone_may_command) {
    throw ConfigError({source.string()}, "link.unsecured_anyone_may_command",
                      "true together with link.identity: choose one");
  }
  if (config.profile.empty()) {
    throw ConfigError({source.string()}, "vehicle.profile",
                      "missing (path to the vehicle profile YAML)");
  }
  return config;
}

DaemonConfig load_config(const std::filesystem::path& path) {
  return parse_config(hal::read_config_file(path), path);
}

}  // namespace zeus::daemon
