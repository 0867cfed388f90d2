// The route on the town map (A* over its lanes), the smoothing of it and the speed limits along
// it, checked against the map's geometry: King Street's eastbound lane is y = -1.75, College
// Street's northbound lane x = 1.75, the lanes are 3.5 m wide.
#include "zeus/reference/planning/route_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "zeus/reference/planning/path_smoother.hpp"
#include "zeus/reference/planning/speed_limits.hpp"
#include "zeus/sim_world/map.hpp"

namespace zeus::reference {
namespace {

const std::filesystem::path kTown =
    std::filesystem::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data/town.osm";

double max_abs_curvature(const Path& path, double from = 0, double to = 1e9) {
  double k = 0;
  for (const auto& p : path.points())
    if (p.s >= from && p.s <= to) k = std::max(k, std::abs(p.curvature));
  return k;
}

TEST(RoutePlanner, AStraightLegStaysOnTheLaneCentre) {
  const auto map = sim_world::load_map(kTown);
  RoutePlanner planner(map);
  RouteFailure failure;
  const auto route = planner.plan({{-150, -1.75}, {-60, -1.75}}, 0.0, &failure);
  ASSERT_TRUE(route) << failure.reason;
  for (const auto& v : route->vertices) {
    EXPECT_NEAR(v.position.y(), -1.75, 0.01);
    EXPECT_FALSE(v.oncoming);
  }
  EXPECT_NEAR(route->cost, 90.0, 2.0);
  const Path path = smooth_path(route->points());
  EXPECT_NEAR(path.length(), 90.0, 2.0);
  for (const auto& p : path.points()) EXPECT_NEAR(p.y, -1.75, 0.01);
}

TEST(RoutePlanner, ALeftTurnAtAJunctionIsSmoothedToACarsRadius) {
  const auto map = sim_world::load_map(kTown);
  RoutePlanner planner(map);
  RouteFailure failure;
  // King Street eastbound, left onto College Street northbound.
  const auto route = planner.plan({{-60, -1.75}, {1.75, 40}}, 0.0, &failure);
  ASSERT_TRUE(route) << failure.reason;
  const Path path = smooth_path(route->points());
  // It ends northbound in College Street's lane, having turned a quarter circle left.
  const auto end = path.points().back();
  EXPECT_NEAR(end.x, 1.75, 0.05);
  EXPECT_NEAR(end.heading - path.points().front().heading, M_PI / 2, 0.05);
  // No bend tighter than a car takes (6 m), and the curvature changes smoothly: no step of
  // more than 0.04 1/m between 1 m vertices (the arc's 1/8 m ramps in over 3 m or more).
  EXPECT_LT(max_abs_curvature(path), 1.0 / 6.0);
  for (std::size_t i = 1; i < path.points().size(); ++i)
    EXPECT_LT(std::abs(path.points()[i].curvature - path.points()[i - 1].curvature), 0.04)
        << "at s = " << path.points()[i].s;
  // Away from the junction it is on the lane centres.
  for (const auto& p : path.points()) {
    if (p.x < -20) {
      EXPECT_NEAR(p.y, -1.75, 0.02) << p.x;
    }
    if (p.y > 25) {
      EXPECT_NEAR(p.x, 1.75, 0.02) << p.y;
    }
  }
}

TEST(RoutePlanner, AWaypointInTheOncomingLaneIsReachedByALaneChange) {
  const auto map = sim_world::load_map(kTown);
  RoutePlanner planner(map);
  RouteFailure failure;
  // The static-obstacle scenario's waypoints: out into the westbound lane and back.
  const auto route = planner.plan(
      {{8, -1.75}, {18, -1.75}, {26, 1.75}, {36, 1.75}, {44, -1.75}, {100, -1.75}}, 0.0, &failure);
  ASSERT_TRUE(route) << failure.reason;
  bool oncoming = false;
  for (const auto& v : route->vertices) oncoming |= v.oncoming;
  EXPECT_TRUE(oncoming);
  const Path path = smooth_path(route->points());
  // Where the box stands (x = 31) the path is in the westbound lane.
  const auto at_box = path.at(path.project({31, 0}).s);
  EXPECT_GT(at_box.y, 1.0);
  EXPECT_NEAR(path.points().back().y, -1.75, 0.05);
  EXPECT_LT(max_abs_curvature(path), 0.2);
}

TEST(RoutePlanner, NoPathIsAnErrorNamingTheWaypoint) {
  const auto map = sim_world::load_map(kTown);
  RoutePlanner planner(map);
  RouteFailure failure;
  EXPECT_FALSE(planner.plan({{-150, -1.75}, {500, 500}}, 0.0, &failure));
  EXPECT_EQ(failure.leg, 1u);
  EXPECT_NE(failure.reason.find("waypoint 1 (500.00, 500.00)"), std::string::npos)
      << failure.reason;
  EXPECT_FALSE(planner.plan({{-150, -1.75}}, 0.0, &failure));
  EXPECT_NE(failure.reason.find("at least two"), std::string::npos);
}

TEST(PathSmoother, KeepsAStraightLineAndPushesAwayFromAnObstacle) {
  const std::vector<Eigen::Vector2d> line{{0, 0}, {50, 0}};
  for (const auto& p : smooth_polyline(line)) EXPECT_NEAR(p.y(), 0, 1e-9);
  const auto pushed = smooth_polyline(line, {}, {{{25, 0.5}, 0.5}});
  double at_obstacle = 0;
  for (const auto& p : pushed)
    if (std::abs(p.x() - 25) < 0.5) at_obstacle = p.y();
  EXPECT_LT(at_obstacle, -0.5);  // moved to the side away from it
  EXPECT_NEAR(pushed.front().y(), 0, 1e-6);
  EXPECT_NEAR(pushed.back().y(), 0, 1e-6);
  EXPECT_THROW(smooth_polyline({{1, 1}, {1, 1}}), std::invalid_argument);
}

TEST(SpeedLimits, PostedLimitLessTheMarginAndTheCurvaturesLimit) {
  // A straight 30 m, then a quarter circle of radius 10 m.
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i <= 30; ++i) points.emplace_back(i, 0);
  for (int k = 1; k <= 16; ++k) {
    const double a = -M_PI / 2 + k * (M_PI / 2) / 16;
    points.emplace_back(30 + 10 * std::cos(a), 10 + 10 * std::sin(a));
  }
  const Path path(points);
  const auto zones = path_speed_limits(
      path, 0, path.length(), {}, [](const Eigen::Vector2d& p) { return p.x() < 15 ? 8.8 : 0.0; });
  auto limit_at = [&](double s) {
    double l = 1e9;
    for (const auto& z : zones)
      if (s >= z.s_begin && s < z.s_end) l = std::min(l, z.limit);
    return l;
  };
  EXPECT_NEAR(limit_at(5), 8.5, 0.25);                  // 8.8 less 0.3, rounded down to 0.25
  EXPECT_GT(limit_at(20), 100);                         // straight and not posted: no zone
  EXPECT_NEAR(limit_at(40), std::sqrt(1.5 * 10), 0.3);  // v = sqrt(a_lat r)
}

}  // namespace
}  // namespace zeus::reference
