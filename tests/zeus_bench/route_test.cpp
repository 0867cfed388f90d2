// Routes: read from YAML with errors at file:line:col, placed in ENU with GeographicLib, and
// the geometry a follower uses along them.
#include "zeus/client/route.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include "zeus/bench/scenario.hpp"
#include "zeus/hal/config_error.hpp"

namespace zeus::client {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_route(text, "r.yaml");
  } catch (const hal::ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Route, PlacesWaypointsInEnuAroundTheOrigin) {
  // 0.001 degrees of latitude is 111.1 m at 43.66 N; of longitude 80.5 m.
  const auto r = parse_route(
      "origin: {lat: 43.6629, lon: -79.3957, alt: 76}\n"
      "route:\n  - {lat: 43.6629, lon: -79.3957}\n  - {lat: 43.6639, lon: -79.3957}\n"
      "  - {lat: 43.6639, lon: -79.3947}\n",
      "r.yaml");
  ASSERT_EQ(r.points().size(), 3u);
  EXPECT_NEAR(r.points()[0].x, 0.0, 1e-6);
  EXPECT_NEAR(r.points()[1].y, 111.1, 0.2);
  EXPECT_NEAR(r.points()[2].x, 80.5, 0.3);
  EXPECT_NEAR(r.length_m(), 111.1 + 80.5, 0.5);
  EXPECT_NEAR(r.start_heading_rad(), M_PI / 2, 1e-3);
  const auto back = r.to_geo(r.points()[2]);
  EXPECT_NEAR(back.lat_deg, 43.6639, 1e-9);
  EXPECT_NEAR(back.lon_deg, -79.3947, 1e-9);
}

TEST(Route, LocatesPointsAlongItAndSaysWhichSide) {
  const auto r = parse_route(
      "route:\n  - {lat: 43.6629, lon: -79.3957}\n  - {lat: 43.6639, lon: -79.3957}\n", "r.yaml");
  const auto place = r.locate({-2.0, 50.0});  // 2 m west of a northbound route: its left
  EXPECT_NEAR(place.along_m, 50.0, 0.01);
  EXPECT_NEAR(place.offset_m, 2.0, 0.01);
  EXPECT_NEAR(r.at(50.0).y, 50.0, 0.01);
  EXPECT_NEAR(r.at(1e6).y, r.points().back().y, 1e-9);  // clamped to the end
}

// The bench's default drive is zeus-sim's default scenario: its route, written as the route file
// the follower reads, loads back in the map's frame with the map's origin.
TEST(Route, TheShippedDefaultScenarioRouteLoadsAsARouteFile) {
  const auto s = bench::load_scenario(std::string(ZEUS_SOURCE_DIR) +
                                      "/hal/sim/world/data/scenarios/default.yaml");
  const auto dir =
      std::filesystem::temp_directory_path() / ("zeus_bench_default_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  bench::write_route_file(s.route, dir / "route.yaml");
  const auto r = load_route(dir / "route.yaml");
  std::filesystem::remove_all(dir);
  EXPECT_GT(r.length_m(), 150.0);
  EXPECT_LT(r.length_m(), 300.0);
  ASSERT_TRUE(r.map().has_value());
  EXPECT_TRUE(std::filesystem::is_regular_file(*r.map())) << r.map()->string();
  // Its origin is the town's: King Street eastbound starts 150 m west, 1.75 m south of it.
  EXPECT_NEAR(r.points()[0].x, -150.0, 0.01);
  EXPECT_NEAR(r.points()[0].y, -1.75, 0.01);
  // The rig zeusd's drivers are set up for: the scenario's VLP-16 and 15 Hz camera.
  EXPECT_EQ(s.rig.lidar_model, "vlp16");
  EXPECT_DOUBLE_EQ(s.rig.lidar_rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(s.rig.camera_rate_hz, 15.0);
}

TEST(Route, BadFilesAreNamedAtTheirPlace) {
  EXPECT_EQ(error_of("route:\n  - {lat: 43.6629, lon: -79.3957}\n"),
            "r.yaml:2:3: route: needs at least two waypoints");
  EXPECT_NE(error_of("route:\n  - {lat: 43.6629, lon: -79.3957}\n  - {lat: 95, lon: 1}\n")
                .find("r.yaml:3:"),
            std::string::npos);
  EXPECT_NE(error_of("route:\n  - {lat: 1, lon: 1}\n  - {lat: 2, lon: 1}\nspeed: 3\n")
                .find("unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("route:\n  - {lat: 1, lon: 1}\n  - {lat: 1, lon: 1}\n").find("the same place"),
            std::string::npos);
  EXPECT_NE(error_of("route:\n  - {lat: 1}\n  - {lat: 2, lon: 1}\n").find("lon"),
            std::string::npos);
}

}  // namespace
}  // namespace zeus::client

namespace zeus::bench {
namespace {

// A world-simulator scenario's route is in its map's ENU frame: read through the map's origin
// it lands on the same metres, and the route file written for the client reads back the same.
TEST(BenchScenario, AWorldScenarioRouteIsPlacedInItsMapsFrame) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("zeus_bench_scenario_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "s.yaml")
      << "map: " << ZEUS_SOURCE_DIR << "/hal/sim/world/data/town.osm\n"
      << "seed: 1\nstart: {x: -60, y: -1.75}\nactors: []\nroute:\n  - [-60, -1.75]\n"
      << "  - [60, -1.75]\n";
  const auto s = load_scenario(dir / "s.yaml");
  EXPECT_EQ(s.file, dir / "s.yaml");
  EXPECT_EQ(s.map.filename(), "town.osm");
  ASSERT_EQ(s.route.points().size(), 2u);
  EXPECT_NEAR(s.route.points()[0].x, -60.0, 1e-6);
  EXPECT_NEAR(s.route.points()[0].y, -1.75, 1e-6);
  EXPECT_NEAR(s.route.length_m(), 120.0, 1e-6);
  write_route_file(s.route, dir / "route.yaml");
  const auto back = client::load_route(dir / "route.yaml");
  EXPECT_NEAR(back.points()[1].x, 60.0, 1e-4);
  EXPECT_NEAR(back.points()[1].y, -1.75, 1e-4);
  std::filesystem::remove_all(dir);
}

// The bench runs zeus-sim's world now: a bare route file says nothing of it, so it is refused at
// its route, saying what --scenario takes instead.
TEST(BenchScenario, ARouteFileIsRefusedSayingWhatChanged) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("zeus_bench_route_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << "speed_mps: 6\nroute:\n  - {lat: 43.6629, lon: -79.3957}\n"
                      << "  - {lat: 43.6639, lon: -79.3957}\n";
  try {
    load_scenario(file);
    ADD_FAILURE() << "accepted";
  } catch (const hal::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string() + ":3:"), std::string::npos) << what;
    EXPECT_NE(what.find("this is a route file"), std::string::npos) << what;
    EXPECT_NE(what.find("zeus-sim"), std::string::npos) << what;
    EXPECT_NE(what.find("hal/sim/world/data/scenarios/default.yaml"), std::string::npos) << what;
  }
  std::filesystem::remove(file);
}

TEST(BenchScenario, AScenarioPointThatIsNotXYIsNamed) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("zeus_bench_bad_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << "map: " << ZEUS_SOURCE_DIR << "/hal/sim/world/data/town.osm\n"
                      << "start: {x: -60, y: -1.75}\nroute:\n  - [-60, -1.75]\n  - [60]\n";
  try {
    load_scenario(file);
    ADD_FAILURE() << "accepted";
  } catch (const hal::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(":5:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("route[1]"), std::string::npos) << e.what();
  }
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace zeus::bench
