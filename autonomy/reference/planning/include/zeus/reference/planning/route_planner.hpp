// The route: A* on a lane graph built from the map zeus-sim drives (sim_world::Map, read from
// OSM by hal/sim/world's loader), through a sequence of waypoints. The graph's vertices are the
// lane centrelines sampled every `spacing_m`, each in the lane's own direction and, at a cost,
// against it (driving in the oncoming lane to pass an obstacle). Edges: along a lane (length),
// lane changes to a neighbouring lane of the same road (length + penalty), and through
// junctions from a lane before it to one after it (length + a cost per radian turned). The
// result is the polyline of the vertices visited, with each turn drawn as the circular arc
// tangent to both lanes and each lane change as a quintic S (no curvature step at its ends);
// the smoother (path_smoother.hpp) then makes the curvature continuous.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "zeus/sim_world/map.hpp"

namespace zeus::reference {

struct RoutePlannerConfig {
  double spacing_m = 2.0;            // between graph vertices along a lane
  double lane_change_length_m = 12;  // ahead distance a lane change takes (about)
  double lane_change_penalty_m = 10;
  double oncoming_factor = 3.0;  // cost per metre driven against a lane's direction
  double turn_penalty_m_per_rad = 8.0;
  double junction_reach_m = 16;  // how far from a junction turns may start and end
  double waypoint_snap_m = 4.0;  // a waypoint farther than this from every lane is an error
};

struct RouteVertex {
  Eigen::Vector2d position;
  std::int64_t road_id = 0;
  bool oncoming = false;  // driven against its lane's direction
};

struct Route {
  std::vector<RouteVertex> vertices;
  double cost = 0;
  std::vector<Eigen::Vector2d> points() const;
};

// A route that cannot be found: which leg and why ("no lane within 4 m of waypoint 2 (x, y)",
// "no path from waypoint 1 to waypoint 2").
struct RouteFailure {
  std::size_t leg = 0;
  std::string reason;
};

class RoutePlanner {
 public:
  RoutePlanner(const sim_world::Map& map, RoutePlannerConfig config = {});

  // The cheapest route from the first waypoint through each following one, starting along
  // `start_heading` (radians, ENU) at the first. Either a route or why not.
  std::optional<Route> plan(const std::vector<Eigen::Vector2d>& waypoints, double start_heading,
                            RouteFailure* failure = nullptr) const;

  std::size_t vertex_count() const { return nodes_.size(); }
  std::size_t edge_count() const;

 private:
  struct Node {
    Eigen::Vector2d p;
    Eigen::Vector2d direction;  // of travel
    std::int64_t road_id;
    bool oncoming;
    int lane;
  };
  struct Edge {
    int to;
    double cost;
  };
  void add_lane(const sim_world::Lane& lane);
  void link_lane_changes(const std::vector<std::vector<int>>& lanes_of_road);
  void link_junctions(const sim_world::Map& map);
  std::optional<int> nearest(const Eigen::Vector2d& p,
                             std::optional<Eigen::Vector2d> heading) const;
  std::optional<std::vector<int>> astar(int from, const Eigen::Vector2d& goal_p,
                                        const std::vector<int>& goals, double* cost) const;

  RoutePlannerConfig config_;
  std::vector<Node> nodes_;
  std::vector<std::vector<Edge>> edges_;
  struct LaneNodes {
    std::int64_t road_id;
    std::vector<int> forward, backward;  // node ids in driving order (backward: reversed)
  };
  std::vector<LaneNodes> lanes_;
};

}  // namespace zeus::reference
