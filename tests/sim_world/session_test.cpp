// A scenario run in process: the driver's pedal (a scenario fault) moves the car, the LIDAR
// sees a kerbside box move through its sweeps exactly as the car's odometry says, the GNSS
// loses its fix in the tunnel and on an outage, and two runs give the same bytes.
#include "zeus/sim_world/session.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "lidar_test_util.hpp"
#include "zeus/gnss/nmea.hpp"
#include "zeus/sim_world/sensor_suite.hpp"
#include "zeus/vehicle/profile.hpp"

namespace zeus::sim_world {
namespace {

const std::filesystem::path kData = std::filesystem::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data";

vehicle::Profile profile() {
  auto loaded = vehicle::load_profile(vehicle::shipped_profile("zeus_dbw"));
  if (!loaded) throw std::runtime_error(loaded.error_message());
  return std::move(loaded).value();
}

Scenario pedal_drive(const std::string& extra = "") {
  return parse_scenario(
      "map: ../town.osm\nstart: {x: -80, y: -1.75, gear: drive}\n"
      "route: [[-80, -1.75], [-20, -1.75]]\n"
      "actors:\n  - {kind: box, name: kerb, position: [-68, -5.5]}\n"
      "faults:\n"
      "  - {t_s: 0, kind: driver_override, accel_pedal_pct: 40, duration_s: 2}\n" +
          extra,
      kData / "scenarios/pedal.yaml");
}

void run_to(Session& session, double t_s) {
  std::vector<dbc::CanFrame> frames;
  while (session.now_ns() < static_cast<std::int64_t>(t_s * 1e9))
    session.advance(session.now_ns() + 10'000'000, frames), frames.clear();
}

TEST(SimWorldSession, TheDriversPedalMovesTheCarAlongItsLane) {
  const vehicle::Profile car = profile();
  const Scenario scenario = pedal_drive();
  Session session(scenario, scenario_map(scenario), car, {});
  run_to(session, 4);
  const TimedPose p = session.ego();
  EXPECT_GT(p.x, -80 + 3);  // moved forward
  EXPECT_NEAR(p.y, -1.75, 0.05);
  EXPECT_NEAR(p.yaw, 0, 1e-3);
  EXPECT_GT(session.judge_result().distance_m, 3);
  EXPECT_EQ(session.judge_result().collisions, 0);
}

// Box points (face towards the car) in the sensor frame over one sweep at t.
struct FacePoints {
  std::vector<double> x_sensor, x_world_by_odometry;
};

FacePoints box_face(const Session& session, const LidarRenderer& renderer, std::int64_t t_ns) {
  const WorldSnapshot snap = session.snapshot(t_ns);
  const GridCaster caster(snap.scene);
  const auto points = test::sweep(
      renderer, caster, [&](std::int64_t ns) { return pose_of(snap.poses.at(ns)); }, t_ns);
  FacePoints out;
  for (const test::WorldPoint& p : points) {
    // The box spans y -6..-5 in the world; the car drives at y = -1.75 (sensor y -4.25..-3.25).
    if (p.sensor.y < -4.2 || p.sensor.y > -3.3 || p.sensor.z < -1.7 || p.sensor.z > -1.0) continue;
    const auto firing_ns = t_ns + static_cast<std::int64_t>(std::llround(p.t_s * 1e9));
    const TimedPose odo = snap.poses.at(firing_ns);
    out.x_sensor.push_back(p.sensor.x);
    // Where the odometry puts the point in the world (the LIDAR is 1.2 m ahead of the axle).
    out.x_world_by_odometry.push_back(odo.x + 1.2 + p.sensor.x);
  }
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(SimWorldSession, ABoxMovesThroughTheCloudsAsTheOdometrySays) {
  const vehicle::Profile car = profile();
  const Scenario scenario = pedal_drive();
  Session session(scenario, scenario_map(scenario), car, {});
  LidarRig rig = default_rig().lidar;
  rig.noise = {0.02, 0};
  const LidarRenderer renderer(rig);
  run_to(session, 1.0);
  const double x1 = session.ego().x;
  const FacePoints first = box_face(session, renderer, session.now_ns());
  run_to(session, 3.0);
  const double x2 = session.ego().x;
  const FacePoints second = box_face(session, renderer, session.now_ns());
  ASSERT_GT(first.x_sensor.size(), 20u);
  ASSERT_GT(second.x_sensor.size(), 20u);
  ASSERT_GT(x2 - x1, 3.0);  // the car really moved
  // The box's near face (x = -68.5) is where the odometry says, point by point, in both sweeps:
  // the sensor-frame cloud moved back by exactly what the car drove.
  for (const FacePoints* f : {&first, &second}) {
    std::vector<double> near;
    const double front =
        *std::min_element(f->x_world_by_odometry.begin(), f->x_world_by_odometry.end());
    for (double x : f->x_world_by_odometry)
      if (x < front + 0.2) near.push_back(x);
    EXPECT_NEAR(median(near), -68.5, 0.03);
  }
  const double moved = *std::min_element(first.x_sensor.begin(), first.x_sensor.end()) -
                       *std::min_element(second.x_sensor.begin(), second.x_sensor.end());
  EXPECT_NEAR(moved, x2 - x1, 0.15);
}

std::string gga_of(const std::vector<std::uint8_t>& bytes) {
  const std::string text(bytes.begin(), bytes.end());
  const auto at = text.find("GGA,");
  return at == std::string::npos ? "" : text.substr(at - 3, text.find('\n', at) - at + 3);
}

int quality_of(const std::string& gga) {
  std::size_t comma = 0;
  for (int i = 0; i < 6; ++i) comma = gga.find(',', comma + 1);
  return gga[comma + 1] - '0';
}

TEST(SimWorldSession, GnssHasRtkInTheOpenNoFixInAnOutageThenSingleFloatFixed) {
  const vehicle::Profile car = profile();
  const Scenario scenario = pedal_drive("  - {t_s: 1, kind: gnss_outage, duration_s: 1}\n");
  Session session(scenario, scenario_map(scenario), car, {});
  GnssStream gnss(session.map(), default_rig(), scenario.noise.gnss, 1, {}, 0);
  std::vector<int> quality;  // per 0.1 s epoch
  std::vector<dbc::CanFrame> frames;
  for (int k = 0; k < 120; ++k) {
    session.advance((k + 1) * 100'000'000LL, frames);
    gnss.run_until(session, session.now_ns(), [&](std::span<const std::uint8_t> b) {
      quality.push_back(quality_of(gga_of({b.begin(), b.end()})));
    });
  }
  ASSERT_GE(quality.size(), 110u);
  EXPECT_EQ(quality[5], 4);    // RTK fixed at 0.5 s
  EXPECT_EQ(quality[15], 0);   // the outage, 1..2 s
  EXPECT_EQ(quality[25], 1);   // single point for 3 s after it
  EXPECT_EQ(quality[55], 5);   // float for 5 s more
  EXPECT_EQ(quality[105], 4);  // fixed again
}

TEST(SimWorldSession, NoGnssFixInTheTunnel) {
  const vehicle::Profile car = profile();
  const Scenario scenario =
      parse_scenario("map: ../town.osm\nstart: {x: 1.75, y: 100, yaw_deg: 90, gear: drive}\n",
                     kData / "scenarios/tunnel.yaml");
  Session session(scenario, scenario_map(scenario), car, {});
  GnssStream gnss(session.map(), default_rig(), scenario.noise.gnss, 1, {}, 0);
  std::vector<dbc::CanFrame> frames;
  session.advance(300'000'000, frames);
  std::string gga;
  gnss.run_until(session, session.now_ns(), [&](std::span<const std::uint8_t> b) {
    gga = gga_of({b.begin(), b.end()});
  });
  EXPECT_EQ(quality_of(gga), 0) << gga;
  EXPECT_EQ(gnss.last().solution.kind, gnss_sim::FixKind::kNone);
}

TEST(SimWorldSession, TheSameScenarioGivesTheSameBytesAndVerdict) {
  const vehicle::Profile car = profile();
  std::string judge[2];
  std::vector<std::uint8_t> wire[2];
  for (int run = 0; run < 2; ++run) {
    const Scenario scenario = load_scenario(kData / "scenarios/default.yaml");
    Session session(scenario, scenario_map(scenario), car, {});
    session.handle({{"cmd", "override"}, {"accel_pedal_pct", 30}, {"duration_s", 2}});
    const SensorRig rig = load_rig(*scenario.rig_path);
    LidarStream lidar(rig.lidar, 0);
    GnssStream gnss(session.map(), rig, scenario.noise.gnss, scenario.seed, {}, 0);
    auto keep = [&](std::span<const std::uint8_t> b) {
      wire[run].insert(wire[run].end(), b.begin(), b.end());
    };
    std::vector<dbc::CanFrame> frames;
    for (int step = 1; step <= 100; ++step) {
      frames.clear();
      session.advance(step * 10'000'000LL, frames);
      for (const auto& f : frames) keep(f.payload());
      gnss.run_until(session, session.now_ns(), keep);
      lidar.run_until(session, session.now_ns(), false, keep, keep);
    }
    judge[run] = to_json(session.judge_result());
  }
  EXPECT_EQ(judge[0], judge[1]);
  EXPECT_GT(wire[0].size(), 800'000u);  // a second of VLP-16 packets and more
  EXPECT_TRUE(wire[0] == wire[1]);
}

}  // namespace
}  // namespace zeus::sim_world
