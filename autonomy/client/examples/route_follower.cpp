// zeus-example-route-follower: drives a route of lat/lon waypoints through the client library.
// Pure pursuit on the route for the steering, a PI loop on the speed for acceleration and brake,
// slowing for the route's bends and to a stop at its end; then it holds the brake, disengages
// and exits 0. Whenever it stops early it says why (and exits 1).
//
// Where the car is: `--localization gnss` takes each GNSS fix (NavSatFix of --gnss) into the
// route's ENU frame with GeographicLib and carries the heading from wheel speed and steering
// between fixes, corrected by the track of successive fixes; `odometry` dead-reckons from the
// route's start pose with the same bicycle model alone (for simulators whose GNSS does not
// follow the car).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <zeus/client/client.hpp>
#include <zeus/client/route.hpp>
#include <zeus/hal/config_error.hpp>

namespace {

using namespace std::chrono_literals;
using namespace zeus::client;

std::atomic<bool> g_stop{false};

struct Settings {
  std::string route_path;
  std::string localization = "gnss";
  std::string gnss = "gnss";
  std::string supervisor_socket = "auto";
  double speed_mps = 6.0;
  double lookahead_min_m = 4.0;
  double lookahead_s = 0.8;  // lookahead distance grows by this many seconds of travel
  double wheelbase_m = 2.7;
  double characteristic_speed_mps = 20.0;  // understeer: yaw gain halves at this speed
  double lat_accel_mps2 = 1.5;             // bends are taken at most this hard
  double max_accel_mps2 = 1.0, max_decel_mps2 = 2.0;
  double timeout_s = 0;  // 0 = no limit
};

struct Pose {
  double x = 0, y = 0, yaw = 0;
};

double wrap(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

// The pose estimate: dead reckoning from wheel speed and road-wheel angle, with GNSS fixes
// (when used) replacing the position and their track correcting the heading.
class Localizer {
 public:
  Localizer(const Settings& s, Pose start) : s_(s), pose_(start) {}

  void predict(double speed_mps, double steer_rad, double dt) {
    std::lock_guard lock(mutex_);
    const double gain = 1.0 / (1.0 + std::pow(speed_mps / s_.characteristic_speed_mps, 2));
    pose_.yaw = wrap(pose_.yaw + speed_mps * std::tan(steer_rad) / s_.wheelbase_m * gain * dt);
    pose_.x += speed_mps * std::cos(pose_.yaw) * dt;
    pose_.y += speed_mps * std::sin(pose_.yaw) * dt;
  }
  void fix(EnuPoint p) {
    std::lock_guard lock(mutex_);
    if (last_fix_) {
      const double dx = p.x - last_fix_->x, dy = p.y - last_fix_->y;
      if (std::hypot(dx, dy) > 1.0) {  // enough travel for the track to mean a heading
        pose_.yaw = wrap(pose_.yaw + 0.5 * wrap(std::atan2(dy, dx) - pose_.yaw));
        last_fix_ = p;
      }
    } else {
      last_fix_ = p;
    }
    pose_.x = p.x;
    pose_.y = p.y;
    ++fixes_;
  }
  Pose pose() const {
    std::lock_guard lock(mutex_);
    return pose_;
  }
  int fixes() const {
    std::lock_guard lock(mutex_);
    return fixes_;
  }

 private:
  const Settings& s_;
  mutable std::mutex mutex_;
  Pose pose_;
  std::optional<EnuPoint> last_fix_;
  int fixes_ = 0;
};

// How fast the route lets the car go at arc length s: its sharpest bend within the next 25 m
// (heading change over 5 m), and stopping at the end with max_decel.
double speed_limit_at(const Route& route, const Settings& s, double along) {
  double v = s.speed_mps;
  for (double d = 0; d < 25.0; d += 2.5) {
    const auto a = route.at(along + d), b = route.at(along + d + 2.5), c = route.at(along + d + 5);
    const double turn =
        std::abs(wrap(std::atan2(c.y - b.y, c.x - b.x) - std::atan2(b.y - a.y, b.x - a.x)));
    const double curvature = turn / 2.5;
    if (curvature > 1e-3) v = std::min(v, std::sqrt(s.lat_accel_mps2 / curvature));
  }
  const double remaining = std::max(0.0, route.length_m() - along - 2.0);  // margin: the lag
  return std::min(v, std::sqrt(2.0 * 0.6 * s.max_decel_mps2 * remaining));
}

int fail(Client& car, const std::string& why) {
  std::printf("route follower stopped: %s\n", why.c_str());
  std::fflush(stdout);
  if (car.holds_lease()) car.disengage();
  return 1;
}

int drive(const Settings& s, const Route& route) {
  ClientConfig config{.name = "route-follower"};
  config.supervisor_socket = s.supervisor_socket;
  Client car(config);
  if (!car.wait_for_daemon(10s)) return std::puts("route follower: no zeusd within 10 s"), 1;
  if (!car.wait_for_vehicle(10s))
    return std::puts("route follower: zeusd has not heard the car within 10 s"), 1;

  Localizer localizer(s, {route.points()[0].x, route.points()[0].y, route.start_heading_rad()});
  std::unique_ptr<Stream<zeus::interface::NavSatFix>> gnss;
  if (s.localization == "gnss") {
    gnss = car.gnss_fix(s.gnss, [&](const zeus::interface::NavSatFix& f) {
      if (f.status.status >= 0) localizer.fix(route.to_enu({f.latitude, f.longitude, f.altitude}));
    });
  }

  Command command{.brake_fraction = 0.5, .gear = Gear::kDrive};
  auto reply = car.arm();
  for (int i = 0; reply && i < 5; ++i) car.send(command), std::this_thread::sleep_for(20ms);
  if (reply) reply = car.engage();
  if (!reply)
    return fail(car, "zeusd refused to " + std::string(reply.timed_out ? "answer" : "engage") +
                         ": " + reply.reason);
  std::printf("engaged; following %s (%.0f m, %zu waypoints) at up to %.1f m/s, localization %s\n",
              route.source().c_str(), route.length_m(), route.points().size(), s.speed_mps,
              s.localization.c_str());
  std::fflush(stdout);

  const auto start = std::chrono::steady_clock::now();
  auto last = start, last_print = start;
  double along = 0, integral = 0, accel_cmd = 0;
  while (!g_stop) {
    std::this_thread::sleep_for(20ms);
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    const double t = std::chrono::duration<double>(now - start).count();
    last = now;
    if (auto lost = car.lease_lost()) return fail(car, "lost the command lease: " + *lost);
    const auto status = car.status();
    if (status && status->mode != zeus::safety::Mode::kEngaged)
      return fail(car,
                  "zeusd left ENGAGED (now " + std::string(zeus::safety::to_string(status->mode)) +
                      (status->faults.empty() ? "" : ", faults: " + status->faults.front()) + ")");
    const auto state = car.vehicle_state().value_or(VehicleState{});
    localizer.predict(state.speed_mps, state.steer_rad, dt);
    const bool drive = state.gear == Gear::kDrive;
    if (!drive && t > 3.0)
      return fail(car, "the car did not report gear D within 3 s (it reports " +
                           std::string(zeus::vehicle::to_string(state.gear)) + ")");
    if (s.timeout_s > 0 && t > s.timeout_s)
      return fail(car, "the route took longer than --timeout");
    if (gnss && t > 3.0 && localizer.fixes() == 0)
      return fail(car, "no GNSS fix on '" + s.gnss + "' within 3 s of engaging");

    const Pose pose = localizer.pose();
    const auto place = route.locate({pose.x, pose.y}, std::max(0.0, along - 2.0));
    along = std::max(along, place.along_m);
    if (std::abs(place.offset_m) > 8.0)
      return fail(car, "the car is " + std::to_string(place.offset_m) + " m off the route");

    // Pure pursuit: the arc through the point one lookahead distance further along the route.
    const double lookahead = std::max(s.lookahead_min_m, s.lookahead_s * state.speed_mps);
    const auto target = route.at(along + lookahead);
    const double alpha = wrap(std::atan2(target.y - pose.y, target.x - pose.x) - pose.yaw);
    const double distance = std::max(1.0, std::hypot(target.x - pose.x, target.y - pose.y));
    const double curvature = 2.0 * std::sin(alpha) / distance;
    command.steer_rad = std::clamp(std::atan(curvature * s.wheelbase_m), -0.5, 0.5);

    // Speed PI towards what the route allows here; acceleration changes slowly (jerk).
    const bool done = along >= route.length_m() - 1.0;
    const double v_ref = done ? 0.0 : speed_limit_at(route, s, along);
    const double error = v_ref - state.speed_mps;
    integral = std::clamp(integral + error * dt, -2.0, 2.0);
    const double wanted =
        std::clamp(0.6 * error + 0.1 * integral, -s.max_decel_mps2, s.max_accel_mps2);
    accel_cmd += std::clamp(wanted - accel_cmd, -2.0 * dt, 2.0 * dt);
    command.accel_mps2 = drive && accel_cmd > 0 ? accel_cmd : 0.0;
    command.brake_fraction = !drive             ? 0.5
                             : accel_cmd < -0.2 ? std::min(1.0, -accel_cmd / 4.0)
                                                : 0.0;
    if (done) command.brake_fraction = std::max(command.brake_fraction, 0.3);
    car.send(command);

    if (now - last_print >= 1s) {
      last_print = now;
      std::printf(
          "t=%5.1f s  along %6.1f/%.1f m  offset %+5.2f m  speed %4.1f m/s (ref %4.1f)  steer "
          "%+5.3f rad\n",
          t, along, route.length_m(), place.offset_m, state.speed_mps, v_ref, command.steer_rad);
      std::fflush(stdout);
    }
    if (done && std::abs(state.speed_mps) < 0.05) {
      for (int i = 0; i < 10; ++i) car.send(command), std::this_thread::sleep_for(20ms);
      const auto end = route.points().back();
      std::printf("route complete: %.1f m in %.1f s, stopped %.2f m from its end\n", along, t,
                  std::hypot(pose.x - end.x, pose.y - end.y));
      return car.disengage() ? 0 : 1;
    }
  }
  return fail(car, "asked to stop (signal)");
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  CLI::App app{"Drives a route of lat/lon waypoints: pure pursuit steering, PI speed control"};
  app.add_option("--route", s.route_path,
                 "route YAML (route: [{lat, lon}, ...]; see zeus/client/route.hpp)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--localization", s.localization, "gnss | odometry")
      ->check(CLI::IsMember({"gnss", "odometry"}))
      ->capture_default_str();
  app.add_option("--gnss", s.gnss, "the GNSS receiver's name in zeusd's drivers")
      ->capture_default_str();
  app.add_option("--supervisor-socket", s.supervisor_socket,
                 "zeusd's local stop socket, which names the supervisor to follow ('auto': the "
                 "domain's default)")
      ->capture_default_str();
  auto* speed =
      app.add_option("--speed", s.speed_mps, "cruise speed, m/s (default: the route's, else 6)")
          ->check(CLI::Range(0.5, 20.0));
  app.add_option("--wheelbase", s.wheelbase_m, "m")
      ->check(CLI::Range(1.0, 6.0))
      ->capture_default_str();
  app.add_option("--timeout", s.timeout_s, "give up after this many seconds (0 = never)")
      ->check(CLI::Range(0.0, 86400.0));
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, [](int) { g_stop = true; });
  std::signal(SIGTERM, [](int) { g_stop = true; });
  try {
    const auto route = load_route(s.route_path);
    if (!*speed && route.speed_mps()) s.speed_mps = *route.speed_mps();
    return drive(s, route);
  } catch (const zeus::hal::ConfigError& e) {
    std::fprintf(stderr, "zeus-example-route-follower: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zeus-example-route-follower: %s\n", e.what());
    return 1;
  }
}
