// zeusd's own configuration (not the vehicle profile): which profile, which bus, loop rates,
// drivers, recording, logging. Loaded from YAML and validated completely before anything starts;
// every error names file:line:col, the key and the offending value. Documented defaults live in
// daemon/config/zeusd.yaml and must match the defaults below (a test checks it).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "zeus/hal/config_error.hpp"
#include "zeus/interface/transforms.hpp"
#include "zeus/safety/limits.hpp"

namespace zeus::daemon {

// file:line:col: key: problem (value), from the common strict YAML reader.
using ConfigError = hal::ConfigError;

// What the safety core does when a driver is not healthy: the core's own type and names.
using HealthReaction = safety::HealthReaction;
enum class DriverKind : std::uint8_t { kGnss, kLidar, kCamera };

const char* to_string(DriverKind kind);

// Per-kind keys (only the block of the driver's kind may be set; see daemon/config/zeusd.yaml).
struct GnssOptions {
  std::string protocol = "auto";  // auto | nmea | oem7: which receiver output is published
  // Local East-North-Up frame (lat, lon, alt above the ellipsoid); with it the published fix
  // has `bias_enu_m` (GNSS minus map) removed.
  std::optional<std::array<double, 3>> origin;
  std::array<double, 3> bias_enu_m{0.0, 0.0, 0.0};
};

struct LidarOptions {
  std::string model = "auto";         // auto (from the packets) | vlp16 | hdl64e_s2 | ...
  std::filesystem::path calibration;  // db.xml or ROS yaml; "" = builtin (VLP-16, HDL-32E)
  std::string return_mode = "all";    // all | strongest | last: returns kept
  double cut_azimuth_deg = 0.0;       // revolutions start at this azimuth
};

struct CameraOptions {
  int width = 0;  // 0 = the device's default
  int height = 0;
  double rate_hz = 0.0;           // asked of the device; 0 = its default
  std::string pixel_format;       // V4L2 FOURCC, "" = default
  std::string encoding = "rgb8";  // rgb8 | bgr8: the raw Image topic's encoding
  bool raw = true;                // publish sensor_msgs/Image
  bool jpeg = false;              // publish sensor_msgs/CompressedImage (format "jpeg")
  // Set: every JPEG is encoded at this quality. Unset: the camera's own JPEG goes out as it came
  // when the camera sends JPEG and the frame keeps its size; other frames are encoded at 85.
  std::optional<int> jpeg_quality;
};

struct DriverConfig {
  std::string name;  // unique, e.g. "gnss", "lidar_top", "camera_front"
  DriverKind kind = DriverKind::kGnss;
  std::string uri;  // hal backend URI, e.g. "tcp:127.0.0.1:3001", "udp::2368"
  double expected_rate_hz = 0.0;
  HealthReaction reaction = HealthReaction::kWarn;
  std::string frame_id;  // header.frame_id of the published samples ("" = the name)
  GnssOptions gnss;
  LidarOptions lidar;
  CameraOptions camera;
};

struct LinkConfig {
  bool enabled = true;              // serve DDS topics and accept commands
  std::uint32_t domain_id = 0;      // Cyclone DDS domain
  double max_command_age_s = 0.05;  // commands stamped older than this are rejected
  // The local stop socket (estop/disengage/reset without DDS, zeusctl ... --local): "auto" =
  // interface::default_stop_socket(domain_id), "" = none, else a path (relative: to the config
  // file). Served whether or not the DDS link is enabled.
  std::string stop_socket = "auto";
  // DDS Security identity directory (`zeusctl keys issue NAME --role zeusd`; relative: to the
  // config file). With it, only participants of the same CAs and governance see zeusd, and
  // commands come only from identities whose permissions allow them.
  std::filesystem::path identity;
  // Without an identity zeusd refuses to start unless this says the risk is accepted: on an
  // unsecured link any process that reaches the DDS domain can arm and drive the car.
  bool unsecured_anyone_may_command = false;
};

struct RecordingConfig {
  std::filesystem::path path;       // record from start-up to this candump -L log ("" = off)
  std::filesystem::path directory;  // where SIGUSR1-started recordings go
};

struct LogConfig {
  std::string level = "info";   // trace|debug|info|warn|error|critical|off
  std::string format = "text";  // text|json (one JSON object per line, for journald/jq)
};

struct DaemonConfig {
  std::filesystem::path source;  // file the config was read from ("" for defaults)

  // vehicle:
  std::filesystem::path profile;  // vehicle profile YAML; relative paths are relative to source
  std::filesystem::path dbc;      // optional DBC override for the profile ("" = profile's own)

  // can:
  std::string bus_uri = "vbus:bench";

  // control:
  double control_rate_hz = 100.0;
  double status_period_s = 1.0;      // status log line / systemd STATUS= refresh
  double shutdown_timeout_s = 15.0;  // SIGTERM while engaged: give up waiting for standstill
  std::uint32_t overrun_streak_unhealthy = 10;  // consecutive overruns that stop the watchdog pet
  std::uint32_t realtime_priority = 0;  // SCHED_FIFO priority of the control thread; 0 = normal

  // drivers:
  double driver_stall_timeout_s = 0.5;  // a worker silent this long is reported dead
  std::vector<DriverConfig> drivers;

  // transforms: the sensors' mounting, published on rt/tf_static (transforms_config.hpp).
  std::vector<interface::StaticTransform> transforms;

  LinkConfig link;
  RecordingConfig recording;
  LogConfig log;

  std::int64_t control_period_ns() const { return std::llround(1e9 / control_rate_hz); }
};

// Parses YAML text; `source` names the file in error messages and anchors relative paths.
DaemonConfig parse_config(std::string_view yaml_text, const std::filesystem::path& source);
// Reads and parses a file; a missing/unreadable file is a ConfigError naming it.
DaemonConfig load_config(const std::filesystem::path& path);

}  // namespace zeus::daemon
