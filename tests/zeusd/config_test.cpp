#include "zeus/daemon/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace zeus::daemon {
namespace {

const std::filesystem::path kSource = "/etc/zeus/zeusd.yaml";

std::string error_of(const std::string& yaml) {
  try {
    parse_config(yaml, kSource);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, ShippedDefaultsMatchBuiltInDefaults) {
  const auto path = std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/config/zeusd.yaml";
  const DaemonConfig shipped = load_config(path);
  const DaemonConfig builtin;
  EXPECT_EQ(shipped.profile, (path.parent_path() / "../profiles/zeus_dbw.yaml").lexically_normal());
  EXPECT_TRUE(shipped.dbc.empty());
  EXPECT_EQ(shipped.bus_uri, builtin.bus_uri);
  EXPECT_EQ(shipped.control_rate_hz, builtin.control_rate_hz);
  EXPECT_EQ(shipped.status_period_s, builtin.status_period_s);
  EXPECT_EQ(shipped.shutdown_timeout_s, builtin.shutdown_timeout_s);
  EXPECT_EQ(shipped.overrun_streak_unhealthy, builtin.overrun_streak_unhealthy);
  EXPECT_EQ(shipped.realtime_priority, 0u);
  EXPECT_EQ(builtin.realtime_priority, 0u);
  EXPECT_EQ(shipped.driver_stall_timeout_s, builtin.driver_stall_timeout_s);
  EXPECT_TRUE(shipped.drivers.empty());
  EXPECT_TRUE(shipped.transforms.empty());
  EXPECT_EQ(shipped.link.enabled, builtin.link.enabled);
  EXPECT_EQ(shipped.link.domain_id, builtin.link.domain_id);
  EXPECT_EQ(shipped.link.max_command_age_s, builtin.link.max_command_age_s);
  EXPECT_EQ(shipped.link.stop_socket, builtin.link.stop_socket);
  EXPECT_EQ(shipped.recording.path, builtin.recording.path);
  EXPECT_EQ(shipped.recording.directory, builtin.recording.directory);
  EXPECT_EQ(shipped.log.level, builtin.log.level);
  EXPECT_EQ(shipped.log.format, builtin.log.format);
}

TEST(Config, ReadsEveryKey) {
  const DaemonConfig c = parse_config(R"(
vehicle: {profile: p/gm.yaml, dbc: /opt/opendbc/gm.dbc}
can: {bus: "socketcan:vcan0"}
control: {rate_hz: 50, status_period_s: 2, shutdown_timeout_s: 3, overrun_streak_unhealthy: 4,
          realtime_priority: 50}
health: {driver_stall_timeout_s: 0.25}
drivers:
  - {name: gnss, kind: gnss, uri: "tcp:127.0.0.1:3001", expected_rate_hz: 10, reaction: slow}
  - {name: lidar, kind: lidar, uri: "udp::2368", expected_rate_hz: 10, reaction: safe_stop}
link: {enabled: false, domain_id: 7, max_command_age_s: 0.2, stop_socket: run/stop.sock}
recording: {path: rec/bus.log, directory: /var/lib/zeusd}
log: {level: debug, format: json}
)",
                                      kSource);
  EXPECT_EQ(c.profile, "/etc/zeus/p/gm.yaml");
  EXPECT_EQ(c.dbc, "/opt/opendbc/gm.dbc");
  EXPECT_EQ(c.bus_uri, "socketcan:vcan0");
  EXPECT_EQ(c.control_rate_hz, 50.0);
  EXPECT_EQ(c.control_period_ns(), 20'000'000);
  EXPECT_EQ(c.status_period_s, 2.0);
  EXPECT_EQ(c.shutdown_timeout_s, 3.0);
  EXPECT_EQ(c.overrun_streak_unhealthy, 4u);
  EXPECT_EQ(c.realtime_priority, 50u);
  EXPECT_EQ(c.driver_stall_timeout_s, 0.25);
  ASSERT_EQ(c.drivers.size(), 2u);
  EXPECT_EQ(c.drivers[1].name, "lidar");
  EXPECT_EQ(c.drivers[1].kind, DriverKind::kLidar);
  EXPECT_EQ(c.drivers[1].uri, "udp::2368");
  EXPECT_EQ(c.drivers[0].reaction, HealthReaction::kSlow);
  EXPECT_EQ(c.drivers[1].reaction, HealthReaction::kSafeStop);
  EXPECT_FALSE(c.link.enabled);
  EXPECT_EQ(c.link.domain_id, 7u);
  EXPECT_EQ(c.link.max_command_age_s, 0.2);
  EXPECT_EQ(c.link.stop_socket, "/etc/zeus/run/stop.sock");  // relative to the config file
  EXPECT_EQ(c.recording.path, "/etc/zeus/rec/bus.log");
  EXPECT_EQ(c.log.format, "json");
}

TEST(Config, IdentityIsAPathAndExcludesTheUnsecuredFlag) {
  const DaemonConfig c = parse_config("vehicle: {profile: a}\nlink: {identity: id}", kSource);
  EXPECT_EQ(c.link.identity, "/etc/zeus/id");
  EXPECT_FALSE(c.link.unsecured_anyone_may_command);
  EXPECT_TRUE(
      parse_config("vehicle: {profile: a}\nlink: {unsecured_anyone_may_command: true}", kSource)
          .link.unsecured_anyone_may_command);
  EXPECT_NE(error_of("vehicle: {profile: a}\nlink: {identity: id, "
                     "unsecured_anyone_may_command: true}")
                .find("link.unsecured_anyone_may_command: true together with link.identity"),
            std::string::npos);
  const DaemonConfig shipped =
      load_config(std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/config/zeusd.yaml");
  EXPECT_EQ(shipped.link.identity, "/etc/zeus/identity");  // the shipped car config is secured
  EXPECT_FALSE(shipped.link.unsecured_anyone_may_command);
}

TEST(Config, StopSocketIsAutoAPathOrOff) {
  EXPECT_EQ(parse_config("vehicle: {profile: a}", kSource).link.stop_socket, "auto");
  EXPECT_EQ(
      parse_config("vehicle: {profile: a}\nlink: {stop_socket: \"\"}", kSource).link.stop_socket,
      "");
  EXPECT_EQ(parse_config("vehicle: {profile: a}\nlink: {stop_socket: /run/z.sock}", kSource)
                .link.stop_socket,
            "/run/z.sock");
  EXPECT_NE(error_of("vehicle: {profile: a}\nlink: {stop_socket: [a]}").find("link.stop_socket"),
            std::string::npos);
}

TEST(Config, ErrorsNameFileLineColumnKeyAndValue) {
  const std::string e = error_of("vehicle: {profile: a.yaml}\ncontrol:\n  rate_hz: fast\n");
  EXPECT_EQ(e, "/etc/zeus/zeusd.yaml:3:12: control.rate_hz: expected a number (fast)");
}

TEST(Config, RejectsOutOfRangeAndNonFinite) {
  EXPECT_NE(error_of("vehicle: {profile: a}\ncontrol: {rate_hz: 5}")
                .find("control.rate_hz: outside [10, 1000] (5)"),
            std::string::npos);
  EXPECT_NE(error_of("vehicle: {profile: a}\ncontrol: {rate_hz: .nan}")
                .find("control.rate_hz: not a finite number (.nan)"),
            std::string::npos);
  EXPECT_NE(error_of("vehicle: {profile: a}\nlink: {domain_id: -1}").find("link.domain_id"),
            std::string::npos);
  EXPECT_NE(error_of("vehicle: {profile: a}\ncontrol: {realtime_priority: 100}")
                .find("control.realtime_priority: outside [0, 99] (100)"),
            std::string::npos)
      << error_of("vehicle: {profile: a}\ncontrol: {realtime_priority: 100}");
}

TEST(Config, RejectsUnknownKeysWithTheirLocation) {
  const std::string e = error_of("vehicle: {profile: a}\ncontrol:\n  rate_hz: 100\n  ratehz: 10\n");
  EXPECT_NE(e.find("zeusd.yaml:4:3: control.ratehz: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("rate_hz"), std::string::npos) << e;  // lists what would be valid
}

TEST(Config, RequiresProfile) {
  EXPECT_NE(error_of("can: {bus: 'vbus:x'}").find("vehicle.profile: missing"), std::string::npos);
  EXPECT_NE(error_of("").find("empty config"), std::string::npos);
}

TEST(Config, RejectsBadEnumsAndBusUris) {
  EXPECT_NE(error_of("vehicle: {profile: a}\nlog: {level: loud}")
                .find("log.level: not one of trace|debug|info|warn|error|critical|off (loud)"),
            std::string::npos);
  EXPECT_NE(error_of("vehicle: {profile: a}\ncan: {bus: vcan0}")
                .find("can.bus: not a bus URI; expected vbus:NAME or socketcan:IFACE (vcan0)"),
            std::string::npos);
  EXPECT_NE(error_of("vehicle: {profile: a}\nlink: {enabled: maybe}")
                .find("link.enabled: expected true or false (maybe)"),
            std::string::npos);
}

TEST(Config, ValidatesDrivers) {
  const std::string head = "vehicle: {profile: a}\ndrivers:\n";
  EXPECT_NE(error_of(head + "  - {name: g, kind: radar, uri: x, expected_rate_hz: 1}")
                .find("drivers[0].kind: not one of gnss|lidar|camera (radar)"),
            std::string::npos);
  EXPECT_NE(error_of(head + "  - {name: g, kind: gnss, uri: x}").find("expected_rate_hz"),
            std::string::npos);
  EXPECT_NE(error_of(head + "  - {name: g, kind: gnss, uri: x, expected_rate_hz: 1}\n" +
                     "  - {name: g, kind: lidar, uri: y, expected_rate_hz: 1}")
                .find("drivers[1].name: used twice (g)"),
            std::string::npos);
  EXPECT_NE(error_of(head + "  - just-a-string").find("drivers[0]"), std::string::npos);
}

TEST(Config, ReadsPerKindDriverKeys) {
  const DaemonConfig c = parse_config(R"(
vehicle: {profile: a}
drivers:
  - {name: gnss, kind: gnss, uri: "tcp:127.0.0.1:5017", expected_rate_hz: 10, protocol: nmea,
     origin: [43.66, -79.39, 76], bias_enu_m: [0.7, 0.9, 1.2], frame_id: gps}
  - {name: lidar, kind: lidar, uri: "udp::2368", expected_rate_hz: 10, model: vlp16,
     return_mode: strongest, cut_azimuth_deg: 180}
  - {name: front, kind: camera, uri: "mjpeg:http://127.0.0.1:8090/stream.mjpg",
     expected_rate_hz: 20, width: 320, height: 240, rate_hz: 20, encoding: bgr8, jpeg: true,
     jpeg_quality: 70, pixel_format: MJPG}
  - {name: rear, kind: camera, uri: "mjpeg:http://127.0.0.1:8091/stream.mjpg",
     expected_rate_hz: 20, jpeg: true}
)",
                                      kSource);
  ASSERT_EQ(c.drivers.size(), 4u);
  EXPECT_EQ(c.drivers[0].gnss.protocol, "nmea");
  ASSERT_TRUE(c.drivers[0].gnss.origin.has_value());
  EXPECT_EQ((*c.drivers[0].gnss.origin)[1], -79.39);
  EXPECT_EQ(c.drivers[0].gnss.bias_enu_m[2], 1.2);
  EXPECT_EQ(c.drivers[0].frame_id, "gps");
  EXPECT_EQ(c.drivers[1].frame_id, "lidar");  // defaults to the name
  EXPECT_EQ(c.drivers[1].lidar.model, "vlp16");
  EXPECT_EQ(c.drivers[1].lidar.return_mode, "strongest");
  EXPECT_EQ(c.drivers[1].lidar.cut_azimuth_deg, 180.0);
  EXPECT_EQ(c.drivers[2].camera.width, 320);
  EXPECT_EQ(c.drivers[2].camera.encoding, "bgr8");
  EXPECT_TRUE(c.drivers[2].camera.jpeg);
  EXPECT_EQ(c.drivers[2].camera.jpeg_quality, 70);
  EXPECT_FALSE(c.drivers[3].camera.jpeg_quality.has_value()) << "unset: the camera's own JPEG";
  EXPECT_EQ(c.drivers[2].camera.pixel_format, "MJPG");
  EXPECT_EQ(c.drivers[1].reaction, HealthReaction::kWarn);
}

TEST(Config, RejectsPerKindKeysOnTheWrongKindAndBadValues) {
  const std::string head =
      "vehicle: {profile: a}\ndrivers:\n  - {name: x, uri: u, expected_rate_hz: 1, ";
  EXPECT_NE(error_of(head + "kind: gnss, model: vlp16}").find("drivers[0].model: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(head + "kind: lidar, model: hdl128}").find("drivers[0].model: not one of"),
            std::string::npos);
  EXPECT_NE(error_of(head + "kind: lidar, calibration: /nonexistent/db.xml}")
                .find("drivers[0].calibration: not a readable file (/nonexistent/db.xml)"),
            std::string::npos);
  EXPECT_NE(error_of(head + "kind: gnss, origin: [91, 0, 0]}")
                .find("drivers[0].origin[0]: outside [-90, 90] (91)"),
            std::string::npos);
  EXPECT_NE(error_of(head + "kind: gnss, bias_enu_m: [1, 1, 1]}").find("needs 'origin'"),
            std::string::npos);
  EXPECT_NE(error_of(head + "kind: camera, encoding: yuv}")
                .find("drivers[0].encoding: not one of rgb8|bgr8 (yuv)"),
            std::string::npos);
  EXPECT_NE(error_of(head + "kind: camera, raw: false}").find("publishes nothing"),
            std::string::npos);
  EXPECT_NE(error_of(head + "kind: camera, reaction: stop}")
                .find("drivers[0].reaction: not one of ignore|warn|slow|safe_stop (stop)"),
            std::string::npos);
  const std::string e = error_of(head + "kind: camera, width: wide}");
  EXPECT_NE(e.find("/etc/zeus/zeusd.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("drivers[0].width: expected an integer (wide)"), std::string::npos) << e;
}

TEST(Config, RejectsKeysGivenTwiceAndBadTriples) {
  EXPECT_NE(error_of("vehicle: {profile: a}\ncontrol: {rate_hz: 50, rate_hz: 60}")
                .find("zeusd.yaml:2:24: control.rate_hz: given twice"),
            std::string::npos)
      << error_of("vehicle: {profile: a}\ncontrol: {rate_hz: 50, rate_hz: 60}");
  const std::string head =
      "vehicle: {profile: a}\ndrivers:\n  - {name: x, uri: u, expected_rate_hz: 1, kind: gnss, ";
  EXPECT_NE(error_of(head + "origin: [1, 2]}").find("drivers[0].origin: expected a list of 3"),
            std::string::npos);
  EXPECT_NE(
      error_of(head + "origin: [1, x, 3]}").find("drivers[0].origin[1]: expected a number (x)"),
      std::string::npos);
}

TEST(Config, ReportsSyntaxErrorsWithLocation) {
  const std::string e = error_of("vehicle: {profile: a\n");
  EXPECT_NE(e.find("/etc/zeus/zeusd.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

TEST(Config, MissingFileIsNamed) {
  try {
    load_config("/nonexistent/zeusd.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/zeusd.yaml: cannot open file");
  }
}

}  // namespace
}  // namespace zeus::daemon
