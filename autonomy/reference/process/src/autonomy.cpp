#include "autonomy.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <thread>
#include <zeus/client/client.hpp>

#include "snapshot.hpp"
#include "zeus/gnss/local_frame.hpp"
#include "zeus/reference/control/nmpc.hpp"
#include "zeus/reference/control/timed_reference.hpp"
#include "zeus/reference/localisation/localiser.hpp"
#include "zeus/reference/perception/lidar_perception.hpp"
#include "zeus/reference/planning/speed_limits.hpp"
#include "zeus/reference/planning/velocity_planner.hpp"
#include "zeus/reference/process/mission.hpp"
#include "zeus/reference/process/object_rules.hpp"
#include "zeus/reference/tracking/tracker.hpp"

namespace zeus::reference::process {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr double kCarFrontM = 3.7;      // rear axle to front bumper: stop lines are for it
constexpr double kStopDecelMps2 = 2.5;  // braking when the controller has no solution
// A stop the process commands itself is a stop point placed where the car can come to rest
// at the planner's comfort deceleration after a jerk-limited ramp to it, fixed when the stop
// begins; the planner and the controller then stop there as at a stop line.
constexpr double kOwnStopDecelMps2 = 1.2;
constexpr double kOwnStopRampS = 0.6;  // the comfort deceleration reached at kJerkMps3
constexpr double kOwnStopMarginM = 1.0;
constexpr std::int64_t kOwnStopId = -999'999;
constexpr double kJerkMps3 = 2.0;
constexpr double kHoldAccelMps2 = -1.5;  // standing: the brake held
constexpr double kStopJerkMps3 = 2.0;    // how the braking fades out as the car comes to rest
// A pedestrian or animal the plan cannot stop for comfortably: braking to near the envelope's
// limits (5 m/s^2, 5 m/s^3), with a margin for the actuator's lag.
constexpr double kUrgentDecelMps2 = 4.0;
constexpr double kUrgentJerkMps3 = 4.0;
constexpr double kBrakeLagS = 0.25;  // how far the car's deceleration lags the command

void say(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

// What the DDS callbacks hand the loop (their threads must not wait on it).
struct Inbox {
  std::mutex mutex;
  std::optional<Eigen::Vector2d> fix;
  double fix_sigma = 0.05, fix_t = -1, fix_utc_s = 0;
  std::optional<Eigen::Vector2d> velocity;
  double velocity_t = -1;
  std::vector<Eigen::Vector3f> cloud;
  bool cloud_new = false;
  double cloud_t = -1;
  std::int64_t cloud_stamp_ns = 0, cloud_mono_ns = 0;  // for --latency-log
  std::vector<std::uint8_t> jpeg;
  bool jpeg_new = false;
  double jpeg_t = -1;
  double state_t = -1;
  std::int64_t state_stamp = 0;
};

// The largest gap between neighbouring beams: how far apart the rows are at a range.
double beam_spacing_rad(const lidar::Calibration& calibration) {
  std::vector<double> elevations;
  for (const lidar::LaserCorrection& l : calibration.lasers)
    elevations.push_back(l.vert_correction_rad);
  std::sort(elevations.begin(), elevations.end());
  double gap = 0;
  for (std::size_t i = 1; i < elevations.size(); ++i)
    gap = std::max(gap, elevations[i] - elevations[i - 1]);
  return gap > 0 ? gap : 2.0 * std::numbers::pi / 180;
}

std::int64_t clock_ns(clockid_t clock) {
  timespec ts{};
  ::clock_gettime(clock, &ts);
  return std::int64_t(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

double seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

}  // namespace

int run(const Options& o, const std::atomic<bool>& stop) {
  const auto t0 = Clock::now();
  Mission m;
  try {
    m = load_mission(o.scenario,
                     o.rig.empty() ? std::nullopt : std::optional<std::filesystem::path>(o.rig));
  } catch (const MissionError& e) {
    // No route: the car is not moved (it stays where it stands, never engaged).
    say(fmt::format("zeus-autonomy: stopping: {}; the car is not engaged", e.what()));
    return 1;
  }
  say(fmt::format("route: {:.1f} m through {} waypoints, {} stop lines on it", m.path.length(),
                  m.scenario.route.size(), m.stops.size()));

  const gnss::LocalFrame frame(
      {m.map.origin.lat_deg,
       m.map.origin.lon_deg,
       m.map.origin.alt_hae_m,
       {o.gnss_bias_enu_m[0], o.gnss_bias_enu_m[1], o.gnss_bias_enu_m[2]}});
  const sim_world::Pose lidar_mount = m.rig.lidar.vehicle_from_lidar;

  client::ClientConfig config{.name = "zeus-autonomy"};
  config.supervisor_socket = o.supervisor_socket;
  client::Client car(config);
  if (!car.wait_for_daemon(10s)) return say("zeus-autonomy: no zeusd within 10 s"), 1;
  if (!car.wait_for_vehicle(10s))
    return say("zeus-autonomy: zeusd has not heard the car within 10 s"), 1;

  Inbox in;
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> latency_log(
      o.latency_log.empty() ? nullptr : std::fopen(o.latency_log.c_str(), "w"), &std::fclose);
  if (!o.latency_log.empty() && !latency_log)
    throw hal::ConfigError(
        fmt::format("--latency-log {}: cannot write: {}", o.latency_log, std::strerror(errno)));
  if (latency_log)
    std::fprintf(latency_log.get(),
                 "# cloud_stamp_ns cloud_received_mono_ns command_sent_mono_ns "
                 "command_sent_realtime_ns sequence\n");
  auto gnss = car.gnss_fix(o.gnss, [&](const interface::NavSatFix& f) {
    if (f.status.status < 0) return;
    const auto enu = frame.to_enu(f.latitude, f.longitude, f.altitude);
    std::lock_guard lock(in.mutex);
    in.fix = Eigen::Vector2d{enu.east_m, enu.north_m};
    const double var = f.position_covariance[0];
    in.fix_sigma = var > 0 ? std::sqrt(var) : 0.05;
    in.fix_t = seconds(t0);
    in.fix_utc_s = f.header.stamp.sec + 1e-9 * f.header.stamp.nanosec;
  });
  auto gnss_velocity =
      car.gnss_velocity(o.gnss, [&](const interface::TwistWithCovarianceStamped& v) {
        if (v.twist.covariance[0] < 0) return;
        std::lock_guard lock(in.mutex);
        in.velocity = Eigen::Vector2d{v.twist.twist.linear.x, v.twist.twist.linear.y};
        in.velocity_t = seconds(t0);
      });
  auto lidar = car.point_cloud(o.lidar, [&](const interface::PointCloud2& c) {
    std::vector<Eigen::Vector3f> points;
    const std::size_t n = std::size_t(c.width) * c.height;
    if (c.point_step < 12 || c.data._length < n * c.point_step) return;
    points.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      float xyz[3];
      std::memcpy(xyz, c.data._buffer + i * c.point_step, sizeof xyz);
      const auto v = lidar_mount.apply({xyz[0], xyz[1], xyz[2]});
      points.emplace_back(float(v.x), float(v.y), float(v.z));
    }
    std::lock_guard lock(in.mutex);
    in.cloud = std::move(points);
    in.cloud_new = true;
    in.cloud_t = seconds(t0);
    in.cloud_stamp_ns = std::int64_t(c.header.stamp.sec) * 1'000'000'000 + c.header.stamp.nanosec;
    in.cloud_mono_ns = clock_ns(CLOCK_MONOTONIC);
  });
  std::unique_ptr<client::Stream<interface::CompressedImage>> camera;
  if (o.camera != "none")
    camera = car.compressed_image(o.camera, [&](const interface::CompressedImage& image) {
      std::lock_guard lock(in.mutex);
      in.jpeg.assign(image.data._buffer, image.data._buffer + image.data._length);
      in.jpeg_new = true;
      in.jpeg_t = seconds(t0);
    });
  car.on_vehicle_state([&](const client::VehicleState&) {
    std::lock_guard lock(in.mutex);
    in.state_t = seconds(t0);
  });

  // Localise before moving: the first fix places the car; the route's first leg gives the
  // heading until the GNSS course corrects it.
  const auto& first = m.path.points().front();
  Localiser localiser(
      {.antenna_forward_m = m.rig.gnss_antenna.x, .antenna_left_m = m.rig.gnss_antenna.y},
      {first.x, first.y, first.heading});
  // Everything the loop needs is made before the car is engaged: from then on a command must
  // follow the last one within zeusd's 100 ms.
  // The cloud is moved into the vehicle frame (ground at z = 0): keep what a car can hit.
  PerceptionConfig perception_config;
  perception_config.crop = {
      .x_min = -10, .x_max = 40, .y_min = -15, .y_max = 15, .z_min = -1.0, .z_max = 2.5};
  // Rows of a far object are a beam spacing apart vertically (1 m at 30 m on a VLP-16): they
  // are one object when they are near each other across the ground.
  perception_config.cluster_z_scale = 0.25;
  LidarPerception perception(perception_config);
  ClassifierConfig classifier;
  classifier.sensor = {lidar_mount.t.x, lidar_mount.t.y, lidar_mount.t.z};
  classifier.beam_spacing_rad = beam_spacing_rad(m.rig.lidar.calibration);
  Tracker tracker({});
  // Aiming 0.2 m before a line leaves room for the braking that fades out at the end.
  VelocityPlanner planner({.max_speed = o.max_speed_mps,
                           .comfort_accel = 1.0,
                           .comfort_decel = 1.2,
                           .max_decel = 3.0,
                           .stop_offset = 0.2});
  ObjectRules object_rules({.comfort_decel = planner.config().comfort_decel,
                            .pedestrian_clearance = planner.config().pedestrian_clearance},
                           m.path, m.map.crosswalks);
  NmpcConfig nmpc_config;
  nmpc_config.limits.accel_min = -3.0;
  nmpc_config.limits.accel_max = 1.5;
  nmpc_config.limits.jerk_max = kJerkMps3;
  nmpc_config.limits.lat_accel_max = 2.0;
  Nmpc nmpc(nmpc_config);
  std::vector<LightHistory> lights(m.map.lights.size());
  const SpeedLimitConfig limit_config{};
  auto posted = [&](const Eigen::Vector2d& p) {
    return sim_world::speed_limit_at(m.scenario, m.map, {p.x(), p.y()});
  };

  client::Command command{.brake_fraction = 0.5, .gear = client::Gear::kDrive};
  auto reply = car.arm();
  for (int i = 0; reply && i < 5; ++i) car.send(command), std::this_thread::sleep_for(20ms);
  if (reply) reply = car.engage();
  if (!reply) {
    say("zeus-autonomy: zeusd refused to " + std::string(reply.timed_out ? "answer" : "engage") +
        ": " + reply.reason);
    return 1;
  }
  car.send(command);  // the hold, at once: the engage reply took part of the 100 ms
  double last_send = seconds(t0);
  say("engaged");

  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o.rate_hz));
  auto next = Clock::now();
  double along = 0, last_print = -1, last_camera_read = -1;
  ControlInput applied{};
  std::vector<SeenObject> seen;  // the last revolution's clusters on the path
  double seen_t = 0;
  // The last revolution and what perception made of it, for the snapshot.
  std::vector<Eigen::Vector3f> last_cloud;
  PerceptionResult last_perception;
  std::vector<ObjectClass> last_classes;
  double last_snapshot = -1e9;
  if (!o.snapshot_dir.empty()) std::filesystem::create_directories(o.snapshot_dir);
  std::string halted;  // why the process is stopping the car itself ("" = driving)
  std::string halted_cause;
  double own_stop_s = -1;  // where that stop ends, on the path (< 0: none)
  std::optional<double> done_since;
  double urgent_until = -1;  // braking for a person or animal beyond the comfort limits
  while (!stop) {
    next += period;
    std::this_thread::sleep_until(next);
    const double t = seconds(t0);
    if (auto lost = car.lease_lost())
      return say("zeus-autonomy: lost the command lease: " + *lost), 1;
    const auto status = car.status();
    if (status && status->mode != client::Mode::kEngaged) {
      say(fmt::format("zeus-autonomy: zeusd left ENGAGED (now {}{})",
                      safety::to_string(status->mode),
                      status->faults.empty() ? "" : ", faults: " + status->faults.front()));
      return 1;
    }
    if (o.timeout_s > 0 && t > o.timeout_s) {
      say("zeus-autonomy: --timeout reached");
      car.disengage();
      return 1;
    }
    // A cycle that starts late (the last one ran long) repeats the last command before its
    // work, so the stream zeusd watches never pauses for longer than one cycle's work.
    if (t - last_send > 1.5 / o.rate_hz) car.send(command), last_send = t;

    // Inputs since the last cycle.
    const auto state = car.vehicle_state().value_or(client::VehicleState{});
    std::vector<Eigen::Vector3f> cloud;
    std::vector<std::uint8_t> jpeg;
    double cloud_t, fix_t, state_t, utc_s;
    std::int64_t cloud_stamp_ns, cloud_mono_ns;
    {
      std::lock_guard lock(in.mutex);
      localiser.odometry(t, state.speed_mps, state.steer_rad);
      if (in.fix) localiser.fix(in.fix_t, *in.fix, in.fix_sigma), in.fix.reset();
      if (in.velocity) localiser.velocity(in.velocity_t, *in.velocity), in.velocity.reset();
      if (in.cloud_new) cloud.swap(in.cloud), in.cloud_new = false;
      if (in.jpeg_new && t - last_camera_read >= 0.1) jpeg.swap(in.jpeg), in.jpeg_new = false;
      cloud_t = in.cloud_t, fix_t = in.fix_t, state_t = in.state_t;
      cloud_stamp_ns = in.cloud_stamp_ns, cloud_mono_ns = in.cloud_mono_ns;
      utc_s = in.fix_utc_s + (fix_t >= 0 ? t - fix_t : 0);  // GNSS time now
    }
    const Pose2 pose = localiser.pose(t);

    // Health: every reason to stop, the first one said.
    std::string problem;
    // In a tunnel (the map says so) there is no fix: odometry carries the estimate through.
    const bool no_sky = m.map.in_tunnel({pose.x, pose.y}) ||
                        m.map.in_tunnel({pose.x + 10 * std::cos(pose.heading),
                                         pose.y + 10 * std::sin(pose.heading)}) ||
                        m.map.in_tunnel({pose.x - 15 * std::cos(pose.heading),
                                         pose.y - 15 * std::sin(pose.heading)});
    const auto health = localiser.health(t, no_sky ? std::optional<double>(30.0) : std::nullopt);
    if (cloud_t < 0 ? t > 3.0 : t - cloud_t > o.sensor_timeout_s)
      problem = fmt::format("the LIDAR stream '{}' stopped ({:.2f} s without a revolution)",
                            o.lidar, cloud_t < 0 ? t : t - cloud_t);
    else if (!health.ok && (fix_t >= 0 || t > 3.0))
      problem = "localisation: " + health.problem;
    else if (state_t < 0 || t - state_t > o.sensor_timeout_s)
      problem = "the vehicle state stopped";
    // Said once per cause (the text goes on counting), and once when it is over.
    const std::string cause = problem.substr(0, problem.find_first_of("0123456789"));
    if (cause != halted_cause) {
      say(problem.empty() ? "zeus-autonomy: resuming: " + halted + " is over"
                          : "zeus-autonomy: stopping the car: " + problem);
      halted_cause = cause;
    }
    halted = problem;

    // Perception and tracking on a new revolution, in the map frame.
    if (!cloud.empty()) {
      const auto result = perception.process(cloud, cloud_t);
      std::vector<Detection> detections;
      const double c = std::cos(pose.heading), s = std::sin(pose.heading);
      last_classes.clear();
      for (const Cluster& cluster : result.clusters) {
        last_classes.push_back(classify_cluster(cluster, result.ground, classifier));
        Detection d = cluster_detection(cluster, last_classes.back());
        const Eigen::Vector3d v = d.position;
        d.position = {pose.x + c * v.x() - s * v.y(), pose.y + s * v.x() + c * v.y(), v.z()};
        detections.push_back(d);
      }
      tracker.update(cloud_t, detections);
      // Every cluster as the path sees it, for the rules that must not wait for a track.
      seen.clear();
      for (std::size_t k = 0; k < detections.size(); ++k) {
        const Detection& d = detections[k];
        const auto at = m.path.project(d.position.head<2>());
        seen.push_back({at.s, at.lateral, 0.5 * std::max(d.size.x(), d.size.y()),
                        height_bounds(result.clusters[k], result.ground, classifier).low,
                        d.object_class});
      }
      seen_t = cloud_t;
      if (!o.snapshot_dir.empty()) last_cloud = std::move(cloud), last_perception = result;
    }

    const double front_s = along + kCarFrontM;
    // Signals ahead: read from the camera while in view.
    if (!jpeg.empty()) {
      last_camera_read = t;
      cv::Mat bgr;
      for (const PathStop& stop_line : m.stops) {
        if (!stop_line.light || stop_line.s_line < front_s - 1 || stop_line.s_line > front_s + 70)
          continue;
        if (bgr.empty()) bgr = cv::imdecode(jpeg, cv::IMREAD_COLOR);
        lights[*stop_line.light].add(utc_s, read_light(bgr, m.rig, m.map.lights[*stop_line.light],
                                                       pose.x, pose.y, pose.heading));
      }
    }

    // Where the car is on the path (progress only goes forward).
    const auto place = m.path.project({pose.x, pose.y});
    if (place.s > along - 5 && place.s < along + 10) along = std::max(along, place.s);

    VelocityPlanInput plan_in;
    plan_in.now = t;
    plan_in.s = along;
    plan_in.speed = std::max(0.0, state.speed_mps);
    plan_in.path_length = m.path.length();
    plan_in.limits = path_speed_limits(m.path, along - 5, along + 150, limit_config, posted);
    std::string light_words;
    for (const PathStop& line : m.stops) {
      if (line.s_line < front_s - 1.0) continue;
      const double s_stop = line.s_line - kCarFrontM;
      if (line.control == sim_world::StopControl::kStopSign) {
        plan_in.stops.push_back({line.node, StopKind::kStopSign, s_stop});
        continue;
      }
      const auto meaning = lights[*line.light].meaning(utc_s, m.map.lights[*line.light]);
      if (line.s_line < front_s + 70)
        light_words += fmt::format(" light {}: {}", line.node, LightHistory::describe(meaning));
      using M = LightHistory::Meaning;
      if (meaning == M::kFlashingRed)
        plan_in.stops.push_back({line.node, StopKind::kStopSign, s_stop});
      else if (meaning == M::kStop || meaning == M::kUnknown)
        plan_in.stops.push_back({line.node, StopKind::kRedLight, s_stop});
    }
    // What the objects around ask: stops, pedestrians, caution near people and animals.
    object_rules.apply(seen, seen_t, tracker.confirmed(), plan_in);
    if (halted.empty()) {
      own_stop_s = -1;
    } else {
      if (own_stop_s < 0) {
        const double v = std::max(0.0, state.speed_mps);
        own_stop_s = along + v * v / (2 * kOwnStopDecelMps2) + v * kOwnStopRampS + kOwnStopMarginM;
      }
      plan_in.stops.push_back({kOwnStopId, StopKind::kStopLine, own_stop_s});
    }
    const VelocityPlan plan = planner.plan(plan_in);

    // The command: the NMPC on the plan, or the process's own stop.
    double accel = 0, steer = applied.steer;
    std::string mpc_words;
    const bool at_end = along > m.path.length() - 1.5 && state.speed_mps < 0.05;
    {
      NmpcProblem mpc;
      mpc.time = t;
      mpc.x0 = {pose.x, pose.y, pose.heading, std::max(0.0, state.speed_mps)};
      // Standing, a held brake is no acceleration the model knows (it would roll backwards):
      // the controller starts from zero there, or the jerk bound and v >= 0 cannot both hold.
      mpc.previous = applied;
      if (state.speed_mps < 0.15) mpc.previous.accel = std::max(0.0, applied.accel);
      mpc.reference = timed_reference(m.path, plan.profile,
                                      {.profile_start_time = t,
                                       .now = t,
                                       .horizon = nmpc_config.horizon,
                                       .dt = nmpc_config.dt});
      const NmpcSolution solution = nmpc.solve(mpc);
      mpc_words = fmt::format("mpc {} ({} SQP, a0 {:+.2f}, ref v1 {:.2f})",
                              to_string(solution.status), solution.sqp_iterations,
                              solution.inputs.empty() ? 0.0 : solution.inputs.front().accel,
                              mpc.reference.empty() ? 0.0 : mpc.reference.front().speed);
      if (solution.inputs.empty() || solution.status == NmpcStatus::kQpFailed ||
          solution.status == NmpcStatus::kBadInput) {
        nmpc.reset();
        accel = std::max(applied.accel - kJerkMps3 / o.rate_hz, -kStopDecelMps2);
      } else {
        accel = solution.inputs.front().accel, steer = solution.inputs.front().steer;
      }
      const auto ahead = plan.profile.at_time(0.5);
      if (state.speed_mps < 0.02 && ahead.v < 0.05) accel = kHoldAccelMps2;
    }
    // Its own stop is in the plan (the controller steers along the path and brakes to the
    // stop point); once standing the brake is held.
    if (!halted.empty() && state.speed_mps < 0.02) accel = kHoldAccelMps2;
    // A person or animal the plan cannot stop for comfortably: the brake comes on harder and
    // faster than the controller's comfort limits allow, up to near the envelope's.
    const bool urgent = object_rules.urgent() && halted.empty();
    if (urgent) accel = std::min(accel, -kUrgentDecelMps2), urgent_until = t + 2.0;
    // The faster jerk lasts while such a brake is released too: coming to rest from it must
    // fade as quickly, or the car would stop with a jolt.
    const double jerk = t < urgent_until ? kUrgentJerkMps3 : kJerkMps3;
    // Coming to rest, the braking fades out (at most sqrt(2 j v)), so the car does not stop
    // with a jolt when the speed reaches zero under a still-firm brake. After a hard brake it
    // fades on the speed the car will have when the brake has followed (it lags the command),
    // or the car would stop under the brake still applied.
    const double fade_speed = t < urgent_until
                                  ? std::max(0.0, state.speed_mps + applied.accel * kBrakeLagS)
                                  : state.speed_mps;
    if (state.speed_mps >= 0.02 && accel < 0)
      accel = std::max(accel, -std::sqrt(2 * kStopJerkMps3 * fade_speed));
    // The NMPC bounds the change per 0.1 s step; the loop runs faster, so per cycle too.
    const double cycle = 1.0 / o.rate_hz;
    accel = std::clamp(accel, applied.accel - jerk * cycle, applied.accel + jerk * cycle);
    steer = std::clamp(steer, applied.steer - nmpc_config.limits.steer_rate_max * cycle,
                       applied.steer + nmpc_config.limits.steer_rate_max * cycle);
    applied = {accel, steer};
    command = {
        .steer_rad = steer, .accel_mps2 = accel, .brake_fraction = 0, .gear = client::Gear::kDrive};
    if (latency_log && !cloud.empty()) {
      // The first command computed from this revolution: its stamp, when it arrived, and when
      // the command leaves (both clocks: zeusd's bus recording is on CLOCK_REALTIME).
      const std::uint64_t sequence = car.next_sequence();
      const std::int64_t mono = clock_ns(CLOCK_MONOTONIC), real = clock_ns(CLOCK_REALTIME);
      car.send(command);
      last_send = seconds(t0);
      std::fprintf(latency_log.get(), "%lld %lld %lld %lld %llu\n", (long long)cloud_stamp_ns,
                   (long long)cloud_mono_ns, (long long)mono, (long long)real,
                   (unsigned long long)sequence);
    } else {
      car.send(command);
      last_send = seconds(t0);
    }

    if (!o.snapshot_dir.empty() && t - last_snapshot >= o.snapshot_every_s) {
      last_snapshot = t;
      SnapshotInput shot{
          .pose = pose,
          .cloud = &last_cloud,
          .perception = &last_perception,
          .cluster_classes = last_classes,
          .tracks = {},
          .path = &m.path,
          .stop_target_s = plan.stop ? plan.stop_target_s : -1,
          .caption = fmt::format("t {:.2f} s  v {:.2f} m/s  a {:+.2f}  stop {}", t, state.speed_mps,
                                 accel, plan.stop ? to_string(plan.stop->kind) : "none")};
      for (const Track& track : tracker.tracks())
        shot.tracks.push_back({track, predict_positions(track, track.time, 12, 0.25)});
      write_snapshot(
          std::filesystem::path(o.snapshot_dir) / fmt::format("snapshot-{:07.2f}.png", t), shot);
    }
    if (t - last_print >= 1.0) {
      last_print = t;
      say(fmt::format(
          "t={:6.1f} s  s {:6.1f}/{:.1f} m  lateral {:+.2f} m  speed {:4.1f} m/s  "
          "accel {:+.2f}  steer {:+.3f}  tracks {} (clusters {}, {} near)  stop {}{}{}  {}{}",
          t, along, m.path.length(), place.lateral, state.speed_mps, accel, steer,
          tracker.confirmed().size(), seen.size(), object_rules.near_path(),
          plan.stop ? to_string(plan.stop->kind) : "none", urgent ? " (urgent)" : "", light_words,
          mpc_words, halted.empty() ? "" : "  HALTED: " + halted));
    }
    if (at_end && halted.empty()) {
      if (!done_since) done_since = t;
      if (t - *done_since > 1.5) {
        say(fmt::format("route complete: {:.1f} m in {:.1f} s", along, t));
        return car.disengage() ? 0 : 1;
      }
    }
  }
  say("zeus-autonomy: asked to stop (signal)");
  car.disengage();
  return 1;
}

}  // namespace zeus::reference::process
