#include "zeus/reference/planning/route_planner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace zeus::reference {
namespace {

constexpr double kMinTurnRadiusM = 8.0;  // what a car takes at town speed without braking hard

Eigen::Vector2d vec(sim_world::Vec2 v) {
  return {v.x, v.y};
}

double angle_between(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
}

// The polyline resampled every `spacing` metres (its own vertices kept where they turn).
std::vector<Eigen::Vector2d> resample(const std::vector<sim_world::Vec2>& line, double spacing) {
  std::vector<Eigen::Vector2d> out;
  if (line.empty()) return out;
  out.push_back(vec(line.front()));
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Eigen::Vector2d a = vec(line[i - 1]), b = vec(line[i]);
    const double length = (b - a).norm();
    if (length < 1e-6) continue;
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / spacing)));
    for (int k = 1; k <= pieces; ++k) out.push_back(a + (b - a) * (double(k) / pieces));
  }
  return out;
}

// The points strictly between a (heading da) and b (heading db): for a turn, straight to the
// arc tangent to both headings' lines, the arc, straight on to b; for a sideways move along
// one heading (a lane change), a quintic S whose slope and curvature are zero at both ends.
std::vector<Eigen::Vector2d> connect(const Eigen::Vector2d& a, const Eigen::Vector2d& da,
                                     const Eigen::Vector2d& b, const Eigen::Vector2d& db) {
  std::vector<Eigen::Vector2d> out;
  const double turn = angle_between(da, db);
  const Eigen::Vector2d d = b - a;
  if (std::abs(turn) < 0.3) {
    const double along = d.dot(da);
    const Eigen::Vector2d left{-da.y(), da.x()};
    const double aside = d.dot(left);
    if (along < 1e-6 || std::abs(aside) < 0.3) return out;
    const int steps = std::max(2, static_cast<int>(along / 0.5));
    for (int k = 1; k < steps; ++k) {
      const double u = double(k) / steps;
      const double blend = u * u * u * (10 - 15 * u + 6 * u * u);
      out.push_back(a + da * (along * u) + left * (aside * blend));
    }
    return out;
  }
  // Corner: where the two headings' lines meet.
  const double denom = da.x() * db.y() - da.y() * db.x();
  const double t = (d.x() * db.y() - d.y() * db.x()) / denom;
  const Eigen::Vector2d corner = a + da * t;
  const double tangent = std::min((corner - a).norm(), (b - corner).norm());
  const Eigen::Vector2d ta = corner - da * tangent, tb = corner + db * tangent;
  const double radius = tangent / std::tan(std::abs(turn) / 2);
  const Eigen::Vector2d normal =
      turn > 0 ? Eigen::Vector2d{-da.y(), da.x()} : Eigen::Vector2d{da.y(), -da.x()};
  const Eigen::Vector2d centre = ta + normal * radius;
  if ((ta - a).norm() > 0.5) out.push_back(ta);
  const int steps = std::max(2, static_cast<int>(radius * std::abs(turn) / 0.5));
  const Eigen::Vector2d r0 = ta - centre;
  for (int k = 1; k < steps; ++k) {
    const double phi = turn * k / steps;
    out.push_back(centre + Eigen::Vector2d{r0.x() * std::cos(phi) - r0.y() * std::sin(phi),
                                           r0.x() * std::sin(phi) + r0.y() * std::cos(phi)});
  }
  out.push_back(tb);
  if ((b - tb).norm() < 0.5) out.pop_back();
  return out;
}

}  // namespace

std::vector<Eigen::Vector2d> Route::points() const {
  std::vector<Eigen::Vector2d> out;
  out.reserve(vertices.size());
  for (const RouteVertex& v : vertices)
    if (out.empty() || (out.back() - v.position).norm() > 1e-6) out.push_back(v.position);
  return out;
}

RoutePlanner::RoutePlanner(const sim_world::Map& map, RoutePlannerConfig config) : config_(config) {
  std::vector<std::vector<int>> lanes_of_road(map.roads.size());
  for (std::size_t r = 0; r < map.roads.size(); ++r) {
    for (const sim_world::Lane& lane : map.roads[r].lane_centrelines) {
      lanes_of_road[r].push_back(static_cast<int>(lanes_.size()));
      add_lane(lane);
    }
  }
  link_lane_changes(lanes_of_road);
  link_junctions(map);
}

void RoutePlanner::add_lane(const sim_world::Lane& lane) {
  const auto points = resample(lane.centre, config_.spacing_m);
  LaneNodes ids{lane.road_id, {}, {}};
  if (points.size() < 2) {
    lanes_.push_back(ids);
    return;
  }
  for (int pass = 0; pass < 2; ++pass) {
    const bool oncoming = pass == 1;
    auto& list = oncoming ? ids.backward : ids.forward;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const std::size_t i = oncoming ? points.size() - 1 - k : k;
      const std::size_t a = i == 0 ? 0 : i - 1, b = std::min(points.size() - 1, i + 1);
      Eigen::Vector2d d = (points[b] - points[a]).normalized();
      if (oncoming) d = -d;
      list.push_back(static_cast<int>(nodes_.size()));
      nodes_.push_back({points[i], d, lane.road_id, oncoming, static_cast<int>(lanes_.size())});
      edges_.emplace_back();
    }
    const double factor = oncoming ? config_.oncoming_factor : 1.0;
    for (std::size_t k = 1; k < list.size(); ++k)
      edges_[list[k - 1]].push_back(
          {list[k], factor * (nodes_[list[k]].p - nodes_[list[k - 1]].p).norm()});
  }
  lanes_.push_back(std::move(ids));
}

// From every vertex to the vertices of the road's other lanes about one lane-change length
// ahead and one lane width aside, in whichever direction that lane is then driven.
void RoutePlanner::link_lane_changes(const std::vector<std::vector<int>>& lanes_of_road) {
  for (const auto& lanes : lanes_of_road) {
    for (int from_lane : lanes) {
      for (int to_lane : lanes) {
        if (from_lane == to_lane) continue;
        for (const auto* from_list : {&lanes_[from_lane].forward, &lanes_[from_lane].backward}) {
          for (int a : *from_list) {
            const Node& na = nodes_[a];
            for (const auto* to_list : {&lanes_[to_lane].forward, &lanes_[to_lane].backward}) {
              for (int b : *to_list) {
                const Node& nb = nodes_[b];
                if (nb.direction.dot(na.direction) < 0.9) continue;  // not driven our way
                const Eigen::Vector2d d = nb.p - na.p;
                const double ahead = d.dot(na.direction);
                const double aside = std::abs(na.direction.x() * d.y() - na.direction.y() * d.x());
                // Between half and all of the comfortable length; shorter costs more.
                if (ahead < config_.lane_change_length_m / 2 - 1e-9 ||
                    ahead > config_.lane_change_length_m + 1e-9)
                  continue;
                if (aside < 1.5 || aside > 5.0) continue;
                edges_[a].push_back({b, d.norm() + config_.lane_change_penalty_m +
                                            2.0 * (config_.lane_change_length_m - ahead)});
              }
            }
          }
        }
      }
    }
  }
}

// Where roads meet (a centre vertex two roads share, as the judge finds them): from a lane's
// vertex before the junction to another lane's vertex after it, when a circle of at least
// kMinTurnRadiusM fits the turn and the chord leaves and enters each lane within 75 degrees.
void RoutePlanner::link_junctions(const sim_world::Map& map) {
  std::vector<Eigen::Vector2d> junctions;
  for (std::size_t i = 0; i < map.roads.size(); ++i)
    for (std::size_t j = i + 1; j < map.roads.size(); ++j)
      for (const auto& a : map.roads[i].centre)
        for (const auto& b : map.roads[j].centre)
          if (sim_world::norm(a - b) < 0.5) junctions.push_back(vec(a));
  const double reach = config_.junction_reach_m;
  for (const Eigen::Vector2d& j : junctions) {
    std::vector<int> before, after;
    for (std::size_t n = 0; n < nodes_.size(); ++n) {
      const Node& node = nodes_[n];
      if (node.oncoming || (node.p - j).norm() > reach) continue;
      const double towards = (j - node.p).dot(node.direction);
      if (towards > 1.0) before.push_back(static_cast<int>(n));
      if (towards < -1.0) after.push_back(static_cast<int>(n));
    }
    for (int a : before) {
      for (int b : after) {
        const Node &na = nodes_[a], &nb = nodes_[b];
        const Eigen::Vector2d chord = nb.p - na.p;
        if (chord.norm() < 2.0) continue;
        const double turn = angle_between(na.direction, nb.direction);
        if (std::abs(turn) > 2.6) continue;  // no U-turns
        const Eigen::Vector2d c = chord.normalized();
        if (std::abs(angle_between(na.direction, c)) > 1.3 ||
            std::abs(angle_between(c, nb.direction)) > 1.3)
          continue;
        if (std::abs(turn) < 0.3) {
          // Straight on: only into a lane that continues this one (no sideways hop).
          const double aside =
              std::abs(na.direction.x() * chord.y() - na.direction.y() * chord.x());
          if (aside > 0.5) continue;
        } else {
          const double tangent = kMinTurnRadiusM * std::tan(std::abs(turn) / 2);
          if ((na.p - j).norm() < tangent || (nb.p - j).norm() < tangent) continue;
        }
        // Priced as driving the lanes through the corner (so cutting it earns nothing), plus
        // the turn: of the chords that fit, the tightest is the cheapest.
        const double through =
            std::abs((j - na.p).dot(na.direction)) + std::abs((nb.p - j).dot(nb.direction));
        edges_[a].push_back({b, std::max(through, chord.norm()) + 0.1 * chord.norm() +
                                    config_.turn_penalty_m_per_rad * std::abs(turn)});
      }
    }
  }
}

std::size_t RoutePlanner::edge_count() const {
  std::size_t n = 0;
  for (const auto& e : edges_) n += e.size();
  return n;
}

std::optional<int> RoutePlanner::nearest(const Eigen::Vector2d& p,
                                         std::optional<Eigen::Vector2d> heading) const {
  std::optional<int> best;
  double best_d = config_.waypoint_snap_m;
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    const Node& node = nodes_[n];
    if (heading ? node.oncoming || node.direction.dot(*heading) < 0.5 : node.oncoming) continue;
    const double d = (node.p - p).norm();
    if (d <= best_d) best_d = d, best = static_cast<int>(n);
  }
  return best;
}

std::optional<std::vector<int>> RoutePlanner::astar(int from, const Eigen::Vector2d& goal_p,
                                                    const std::vector<int>& goals,
                                                    double* cost) const {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> g(nodes_.size(), inf);
  std::vector<int> parent(nodes_.size(), -1);
  std::vector<char> is_goal(nodes_.size(), 0);
  for (int n : goals) is_goal[n] = 1;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  // Admissible: every edge costs at least its straight-line length.
  auto h = [&](int n) { return (nodes_[n].p - goal_p).norm(); };
  g[from] = 0;
  open.push({h(from), from});
  while (!open.empty()) {
    const auto [f, n] = open.top();
    open.pop();
    if (f - h(n) > g[n] + 1e-9) continue;
    if (is_goal[n] && n != from) {
      std::vector<int> path{n};
      while (parent[path.back()] >= 0) path.push_back(parent[path.back()]);
      std::reverse(path.begin(), path.end());
      *cost = g[n];
      return path;
    }
    for (const Edge& e : edges_[n]) {
      const double candidate = g[n] + e.cost;
      if (candidate < g[e.to]) {
        g[e.to] = candidate;
        parent[e.to] = n;
        open.push({candidate + h(e.to), e.to});
      }
    }
  }
  return std::nullopt;
}

std::optional<Route> RoutePlanner::plan(const std::vector<Eigen::Vector2d>& waypoints,
                                        double start_heading, RouteFailure* failure) const {
  auto fail = [&](std::size_t leg, std::string why) -> std::optional<Route> {
    if (failure) *failure = {leg, std::move(why)};
    return std::nullopt;
  };
  if (waypoints.size() < 2) return fail(0, "a route needs at least two waypoints");
  const Eigen::Vector2d heading{std::cos(start_heading), std::sin(start_heading)};
  auto current = nearest(waypoints[0], heading);
  if (!current)
    return fail(0, fmt::format("no lane driven at heading {:.0f} deg within {:.1f} m of waypoint 0 "
                               "({:.2f}, {:.2f})",
                               start_heading * 180 / M_PI, config_.waypoint_snap_m,
                               waypoints[0].x(), waypoints[0].y()));
  Route route;
  route.vertices.push_back({nodes_[*current].p, nodes_[*current].road_id, false});
  for (std::size_t w = 1; w < waypoints.size(); ++w) {
    // Every vertex (either direction) nearest the waypoint is a goal.
    std::vector<int> goals;
    double best = config_.waypoint_snap_m;
    for (std::size_t n = 0; n < nodes_.size(); ++n)
      best = std::min(best, (nodes_[n].p - waypoints[w]).norm());
    for (std::size_t n = 0; n < nodes_.size(); ++n)
      if ((nodes_[n].p - waypoints[w]).norm() <= best + 1e-6) goals.push_back(static_cast<int>(n));
    if (goals.empty())
      return fail(w, fmt::format("no lane within {:.1f} m of waypoint {} ({:.2f}, {:.2f})",
                                 config_.waypoint_snap_m, w, waypoints[w].x(), waypoints[w].y()));
    double cost = 0;
    const auto leg = astar(*current, waypoints[w], goals, &cost);
    if (!leg)
      return fail(w, fmt::format("no path on the lane graph from waypoint {} to waypoint {} "
                                 "({:.2f}, {:.2f})",
                                 w - 1, w, waypoints[w].x(), waypoints[w].y()));
    for (std::size_t k = 1; k < leg->size(); ++k) {
      const Node& from = nodes_[(*leg)[k - 1]];
      const Node& n = nodes_[(*leg)[k]];
      if (from.lane != n.lane) {
        for (const Eigen::Vector2d& p : connect(from.p, from.direction, n.p, n.direction))
          route.vertices.push_back({p, n.road_id, n.oncoming});
      }
      route.vertices.push_back({n.p, n.road_id, n.oncoming});
    }
    route.cost += cost;
    current = leg->back();
  }
  return route;
}

}  // namespace zeus::reference
