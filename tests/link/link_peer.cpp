// A real process on either side of the link, for the integration tests.
//   link_peer daemon [--sensors] [--iface IF --peer ADDR]: hosts the real zeus_link daemon side;
//     requests follow the safety core's real transition table (guards are zeusd's business);
//     publishes vehicle state (a point-mass model following the commands), status and, with
//     --sensors, one sample of every sensor stream per 100 ms. Prints what it sees on stdout.
//   link_peer drive [--name N] [--rate HZ] [--commands N] [--iface IF --peer ADDR]: a client that
//     arms, engages, then commands at HZ (N commands, then only heartbeats; 0 = forever).
//   link_peer observe [--seconds S]: a sensor-only client (it never commands): DAEMON or
//     NO_DAEMON once it looked for the daemon, then FIXES <n>, the GNSS fixes it received in S s.
//   All take --identity DIR (DDS Security); each peer Cyclone refused is printed as
//   "SECURITY <sentence>" (daemon, as it happens) or after NO_DAEMON (drive, observe).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <thread>
#include <vector>

#include "zeus/client/client.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/interface/names.hpp"
#include "zeus/interface/security.hpp"
#include "zeus/interface/text.hpp"
#include "zeus/interface/time.hpp"
#include "zeus/link/daemon_link.hpp"
#include "zeus/link/wire_codes.hpp"
#include "zeus/safety/transitions.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

namespace itf = zeus::interface;
using namespace std::chrono_literals;

void line(const std::string& text) {
  std::fputs((text + "\n").c_str(), stdout);
  std::fflush(stdout);
}

std::string g_identity;

itf::DdsConfig dds_config(const std::string& iface, const std::string& peer) {
  itf::DdsConfig dds{itf::domain_from_env(), {}, g_identity};
  if (!iface.empty()) dds.config_xml = itf::two_host_config_xml(iface, {peer});
  return dds;
}

void publish_sensors(zeus::link::DaemonLink& link, std::uint32_t n) {
  const std::int64_t now = zeus::hal::realtime_ns();
  char frame[] = "sensor";
  // A 4x2 XYZI cloud whose bytes are a known pattern.
  static std::vector<std::uint8_t> cloud_bytes(8 * 16);
  for (std::size_t i = 0; i < cloud_bytes.size(); ++i) {
    cloud_bytes[i] = static_cast<std::uint8_t>(i + n);
  }
  char fx[] = "x", fy[] = "y", fz[] = "z", fi[] = "intensity";
  itf::PointField fields[4] = {{fx, 0, 7, 1}, {fy, 4, 7, 1}, {fz, 8, 7, 1}, {fi, 12, 7, 1}};
  itf::PointCloud2 cloud{};
  cloud.header = {itf::to_time(now), frame};
  cloud.height = 2;
  cloud.width = 4;
  itf::borrow(cloud.fields, fields, 4);
  cloud.point_step = 16;
  cloud.row_step = 64;
  itf::borrow(cloud.data, cloud_bytes.data(), cloud_bytes.size());
  cloud.is_dense = true;
  link.publish_point_cloud("top", cloud);

  static std::vector<std::uint8_t> pixels(4 * 3 * 3, 7);
  char rgb8[] = "rgb8";
  itf::Image image{};
  image.header = {itf::to_time(now), frame};
  image.height = 3;
  image.width = 4;
  image.encoding = rgb8;
  image.step = 12;
  itf::borrow(image.data, pixels.data(), pixels.size());
  link.publish_image("front", image);

  static std::vector<std::uint8_t> jpeg = {0xff, 0xd8, 0xff, 0xd9};
  char fmt_jpeg[] = "jpeg";
  itf::CompressedImage compressed{};
  compressed.header = {itf::to_time(now), frame};
  compressed.format = fmt_jpeg;
  itf::borrow(compressed.data, jpeg.data(), jpeg.size());
  link.publish_compressed_image("front", compressed);

  itf::NavSatFix fix{};
  fix.header = {itf::to_time(now), frame};
  fix.status.status = sensor_msgs_msg_NavSatStatus_Constants_STATUS_FIX;
  fix.status.service = sensor_msgs_msg_NavSatStatus_Constants_SERVICE_GPS;
  fix.latitude = 43.6629;
  fix.longitude = -79.3957;
  fix.altitude = 90.0;
  fix.position_covariance[0] = fix.position_covariance[4] = 0.25;
  fix.position_covariance[8] = 1.0;
  fix.position_covariance_type = sensor_msgs_msg_NavSatFix_Constants_COVARIANCE_TYPE_DIAGONAL_KNOWN;
  link.publish_gnss_fix("main", fix);

  itf::TwistWithCovarianceStamped vel{};
  vel.header = {itf::to_time(now), frame};
  vel.twist.twist.linear.x = 1.5;
  vel.twist.covariance[0] = 0.01;
  link.publish_gnss_velocity("main", vel);

  itf::GnssHeading heading{};
  heading.header = {itf::to_time(now), frame};
  heading.heading_rad = 1.25;
  heading.heading_variance_rad2 = 0.001;
  heading.baseline_m = 1.2;
  heading.valid = true;
  link.publish_gnss_heading("main", heading);

  itf::Imu imu{};
  imu.header = {itf::to_time(now), frame};
  imu.orientation.w = 1.0;
  imu.linear_acceleration.z = 9.81;
  imu.angular_velocity_covariance[0] = 1e-4;
  link.publish_imu("main", imu);
}

int run_daemon(bool sensors, const std::string& iface, const std::string& peer) {
  zeus::link::LinkConfig config;
  config.dds = dds_config(iface, peer);
  zeus::link::DaemonLink link(config);
  line("READY " + link.participant_id());
  zeus::safety::Mode mode = zeus::safety::Mode::kStandby;
  double speed_mps = 0.0, steer_rad = 0.0, accel_mps2 = 0.0;
  zeus::vehicle::Gear gear = zeus::vehicle::Gear::kPark;
  std::int64_t last_command_ns = 0;
  char frame[] = "base_link";
  std::size_t refusals_printed = 0;
  for (std::uint32_t step = 0; !g_stop; ++step) {
    const auto refusals = itf::security_refusals();
    for (; refusals_printed < refusals.size(); ++refusals_printed) {
      line("SECURITY " + refusals[refusals_printed]);
    }
    for (const auto& r : link.take_requests()) {
      const auto next = zeus::safety::next_mode(mode, zeus::safety::event_of(r.request));
      zeus::safety::RequestReply reply{
          r.request, next.has_value(),
          next ? zeus::safety::Refusal::kNone : zeus::safety::Refusal::kNotAllowedInMode,
          next.value_or(mode)};
      mode = reply.mode_after;
      link.reply(r, reply);
      line(std::string("REQUEST ") + zeus::safety::to_string(r.request) + " " +
           (reply.accepted ? "accepted" : "refused") + " " + zeus::safety::to_string(mode) +
           " from " + r.client_name);
    }
    if (auto c = link.take_command()) {
      last_command_ns = c->command.stamp_ns;
      char text[256];
      std::snprintf(text, sizeof text, "COMMAND %llu steer=%.4f accel=%.3f brake=%.3f gear=%s",
                    static_cast<unsigned long long>(c->command.sequence),
                    c->command.steer_angle_rad, c->command.accel_mps2, c->command.brake_decel_mps2,
                    zeus::vehicle::to_string(c->command.gear));
      line(text);
      if (mode == zeus::safety::Mode::kEngaged) {
        steer_rad = c->command.steer_angle_rad;
        accel_mps2 = c->command.accel_mps2;
        if (c->command.gear != zeus::safety::Gear::kNone) {
          gear = c->command.gear;
        }
      }
    }
    for (const auto& e : link.take_events()) {
      line(std::string("EVENT ") + zeus::link::to_string(e.kind) + " " + e.participant + " " +
           e.detail);
      if ((e.kind == zeus::link::LinkEvent::Kind::kLeaseLost) &&
          mode == zeus::safety::Mode::kEngaged) {
        mode = zeus::safety::Mode::kSafeStop;  // what zeusd's watchdog does
        line("SAFE_STOP");
      }
    }
    link.tick();
    if (mode != zeus::safety::Mode::kEngaged) accel_mps2 = speed_mps > 0 ? -2.0 : 0.0;
    speed_mps = std::max(0.0, speed_mps + accel_mps2 * 0.01);
    if (step % 2 == 0) {
      itf::VehicleState s{};
      s.header.stamp = itf::to_time(zeus::hal::realtime_ns());
      itf::set_text(s.header.frame_id, std::string(frame));
      s.speed_mps = speed_mps;
      s.steer_rad = steer_rad;
      s.gear = zeus::link::to_wire(gear);
      for (double& w : s.wheel_speed_mps) w = speed_mps;
      s.bywire_enabled = mode == zeus::safety::Mode::kEngaged;
      link.publish_vehicle_state(s);
    }
    if (step % 5 == 0) {
      zeus::link::StatusInputs in;
      in.mode = mode;
      in.feedback_complete = true;  // this stand-in daemon has no car to wait for
      in.command_timeout_s = 0.1;
      in.now_mono_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::steady_clock::now().time_since_epoch())
                           .count();
      in.command_age_s =
          last_command_ns == 0 ? -1.0 : static_cast<double>(in.now_mono_ns - last_command_ns) / 1e9;
      zeus::hal::DriverHealth lidar;
      lidar.name = "lidar_top";
      lidar.status = zeus::hal::HealthStatus::kOk;
      lidar.expected_rate_hz = 10;
      lidar.measured_rate_hz = 10;
      lidar.last_sample_ns = in.now_mono_ns - 30'000'000;
      in.sensors.push_back(lidar);
      link.publish_status(in);
    }
    if (sensors && step % 10 == 0) publish_sensors(link, step);
    std::this_thread::sleep_for(10ms);
  }
  return 0;
}

int run_drive(const std::string& name, double rate_hz, int commands, int lease_ms,
              const std::string& iface, const std::string& peer) {
  zeus::client::ClientConfig config;
  config.name = name;
  config.timing.liveliness_lease_ns = static_cast<std::int64_t>(lease_ms) * 1'000'000;
  config.heartbeat_period = std::chrono::milliseconds(std::max(5, lease_ms / 5));
  config.dds = dds_config(iface, peer);
  config.reply_timeout = 3s;
  zeus::client::Client car(config);
  car.on_lease_lost([](const std::string& why) { line("LEASE_LOST " + why); });
  line("CLIENT " + car.id());
  if (!car.can_command()) {
    line("CANNOT_COMMAND " + car.command_refusal());
    return 4;
  }
  if (!car.wait_for_daemon(10s)) {
    line("NO_DAEMON " + car.security_diagnosis());
    return 2;
  }
  for (auto kind : {zeus::client::Request::kArm, zeus::client::Request::kEngage}) {
    const auto reply = car.request(kind);
    if (!reply) {
      line(std::string("REFUSED ") + zeus::safety::to_string(kind) + " " + reply.reason);
      return 3;
    }
  }
  line("ENGAGED");
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  int sent = 0;
  while (!g_stop) {
    if (commands == 0 || sent < commands) {
      zeus::client::Command command;
      command.steer_rad = 0.01 * sent;
      command.accel_mps2 = 0.5;
      command.gear = zeus::client::Gear::kDrive;
      car.send(command);
      if (++sent == commands) line("COMMANDS_DONE");
    }
    std::this_thread::sleep_for(period);
  }
  return 0;
}

int run_observe(double seconds, const std::string& iface, const std::string& peer) {
  zeus::client::ClientConfig config;
  config.name = "observer";
  config.dds = dds_config(iface, peer);
  config.supervisor_socket = "";
  zeus::client::Client car(config);
  std::atomic<int> fixes{0};
  const auto stream = car.gnss_fix("main", [&](const itf::NavSatFix&) { ++fixes; });
  const auto waited = std::chrono::duration<double>(seconds / 2);
  if (car.wait_for_daemon(std::chrono::duration_cast<std::chrono::milliseconds>(waited))) {
    line("DAEMON");
  } else {
    line("NO_DAEMON " + car.security_diagnosis());
  }
  const auto until = std::chrono::steady_clock::now() + waited;
  while (!g_stop && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(20ms);
  line("FIXES " + std::to_string(fixes.load()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  CLI::App app{"zeus link test peer"};
  app.require_subcommand(1);
  std::string iface, peer = "127.0.0.1", name = "drive";
  bool sensors = false;
  double rate_hz = 50;
  int commands = 0;
  int lease_ms = 100;
  auto* daemon = app.add_subcommand("daemon", "host the daemon side");
  daemon->add_flag("--sensors", sensors, "publish every sensor stream at 10 Hz");
  auto* drive = app.add_subcommand("drive", "arm, engage and command");
  drive->add_option("--name", name);
  drive->add_option("--rate", rate_hz)->check(CLI::Range(1.0, 1000.0));
  drive->add_option("--commands", commands, "0 = forever");
  drive->add_option("--lease-ms", lease_ms, "liveliness lease")->check(CLI::Range(20, 1000));
  double seconds = 4.0;
  auto* observe = app.add_subcommand("observe", "read the GNSS stream, command nothing");
  observe->add_option("--seconds", seconds, "how long to look")->check(CLI::Range(0.5, 60.0));
  for (auto* sub : {daemon, drive, observe}) {
    sub->add_option("--identity", g_identity, "DDS Security identity directory");
    sub->add_option("--iface", iface, "two-host config on this interface");
    sub->add_option("--peer", peer, "peer address for --iface");
  }
  CLI11_PARSE(app, argc, argv);
  try {
    if (*daemon) return run_daemon(sensors, iface, peer);
    if (*observe) return run_observe(seconds, iface, peer);
    return run_drive(name, rate_hz, commands, lease_ms, iface, peer);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "link_peer: %s\n", e.what());
    return 1;
  }
}
