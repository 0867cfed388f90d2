#include "zeus/reference/process/mission.hpp"

#include <algorithm>
#include <cmath>

#include "zeus/reference/planning/path_smoother.hpp"
#include "zeus/reference/planning/route_planner.hpp"

namespace zeus::reference::process {

Mission load_mission(const std::filesystem::path& scenario_path,
                     const std::optional<std::filesystem::path>& rig_path) {
  Mission m;
  m.scenario = sim_world::load_scenario(scenario_path);
  m.map = sim_world::scenario_map(m.scenario);
  if (rig_path)
    m.rig = sim_world::load_rig(*rig_path);
  else if (m.scenario.rig_path)
    m.rig = sim_world::load_rig(*m.scenario.rig_path);
  else
    m.rig = sim_world::default_rig();

  std::vector<Eigen::Vector2d> waypoints;
  for (const auto& w : m.scenario.route) waypoints.emplace_back(w.x, w.y);
  if (waypoints.size() < 2)
    throw MissionError(hal::ConfigPlace{scenario_path.string()}, "route",
                       "needs at least two waypoints");
  const Eigen::Vector2d first = waypoints[1] - waypoints[0];
  RoutePlanner planner(m.map);
  RouteFailure failure;
  const auto route = planner.plan(waypoints, std::atan2(first.y(), first.x()), &failure);
  if (!route) throw MissionError("no route: " + failure.reason);
  m.path = smooth_path(route->points());

  // Stop lines the path crosses in their direction of travel.
  for (const sim_world::StopLine& line : m.map.stop_lines) {
    const Eigen::Vector2d a{line.a.x, line.a.y}, b{line.b.x, line.b.y};
    const Eigen::Vector2d travel{line.travel.x, line.travel.y};
    for (std::size_t i = 1; i < m.path.points().size(); ++i) {
      const auto& p0 = m.path.points()[i - 1];
      const auto& p1 = m.path.points()[i];
      const Eigen::Vector2d q0{p0.x, p0.y}, q1{p1.x, p1.y};
      // Segment q0-q1 against segment a-b.
      const Eigen::Vector2d r = q1 - q0, e = b - a;
      const double denom = r.x() * e.y() - r.y() * e.x();
      if (std::abs(denom) < 1e-9) continue;
      const Eigen::Vector2d w = a - q0;
      const double t = (w.x() * e.y() - w.y() * e.x()) / denom;
      const double u = (w.x() * r.y() - w.y() * r.x()) / denom;
      if (t < 0 || t > 1 || u < -0.05 || u > 1.05) continue;
      if (r.normalized().dot(travel) < 0.7) continue;
      PathStop stop{line.node_id, line.control, p0.s + t * (p1.s - p0.s), std::nullopt};
      for (std::size_t k = 0; k < m.map.lights.size(); ++k)
        if (m.map.lights[k].node_id == line.node_id) stop.light = k;
      m.stops.push_back(stop);
      break;
    }
  }
  std::sort(m.stops.begin(), m.stops.end(),
            [](const PathStop& x, const PathStop& y) { return x.s_line < y.s_line; });
  return m;
}

LightReading read_light(const cv::Mat& bgr, const sim_world::SensorRig& rig,
                        const sim_world::TrafficLightSpec& light, double x, double y, double yaw) {
  using sim_world::LightColour;
  LightReading out;
  if (bgr.empty()) return out;
  const sim_world::Pose world_from_vehicle = sim_world::Pose::planar(x, y, yaw);
  const sim_world::Pose camera_from_world =
      (world_from_vehicle * rig.camera.rig.vehicle_from_camera).inverse();
  const LightColour lamps[3] = {LightColour::kRed, LightColour::kYellow, LightColour::kGreen};
  std::vector<sim_world::Vec3> points;
  for (const LightColour lamp : lamps)
    points.push_back(camera_from_world.apply(sim_world::lamp_centre(light, lamp)));
  for (const auto& p : points)
    if (p.z < 2.0) return out;
  const auto pixels = sim_world::project(rig.camera.rig.intrinsics, points);
  const double fx = rig.camera.rig.intrinsics.fx;
  const double lamp_px = fx * 0.1 / points[0].z;  // half the disc
  if (lamp_px < 1.5) return out;                  // farther than about 60 m: too few pixels
  // The head's box widened by 0.6 m each way: a heading error of 0.01 rad moves it 0.4 m at
  // 40 m. Inside it the lit lamp is the saturated colour; which lamp is lit is its hue.
  const double margin = std::max(4.0, fx * 0.6 / points[0].z);
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (const auto& p : pixels)
    u0 = std::min(u0, p.x), u1 = std::max(u1, p.x), v0 = std::min(v0, p.y), v1 = std::max(v1, p.y);
  const cv::Rect box(cv::Point(int(u0 - margin), int(v0 - margin)),
                     cv::Point(int(u1 + margin) + 1, int(v1 + margin) + 1));
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  if ((box & image) != box) return out;  // not wholly in the picture
  out.in_view = true;
  int count[3] = {0, 0, 0};  // red, yellow, green pixels
  for (int v = box.y; v < box.y + box.height; ++v) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(v);
    for (int u = box.x; u < box.x + box.width; ++u) {
      const int b = row[u][0], g = row[u][1], r = row[u][2];
      // A lit lamp renders at about half its paint's values (red 12,7,139 BGR; yellow
      // 0,112,138; green 44,141,22), a dark one near 18 grey; the sky is bright and blue.
      if (r >= 80 && 2 * g < r && 2 * b < r) ++count[0];
      if (r >= 80 && 10 * g >= 6 * r && 10 * b < 4 * r) ++count[1];
      if (g >= 80 && 10 * r < 6 * g && 10 * b < 6 * g) ++count[2];
    }
  }
  const int lit = static_cast<int>(std::max_element(count, count + 3) - count);
  const double area = std::max(1.0, 0.25 * lamp_px * lamp_px);  // a quarter of the lamp
  if (count[lit] >= area) out.colour = lamps[lit];
  return out;
}

void LightHistory::add(double t, LightReading reading) {
  using sim_world::LightColour;
  if (!reading.in_view) return;
  readings_.emplace_back(t, reading.colour);
  while (readings_.size() > 10) readings_.pop_front();
  // Flashing: lit and dark alternating at least twice each way within the window, one colour.
  int red = 0, yellow = 0, green = 0, dark = 0, changes = 0;
  std::optional<bool> last_lit;
  for (const auto& [when, colour] : readings_) {
    if (t - when > 1.5) continue;
    red += colour == LightColour::kRed;
    yellow += colour == LightColour::kYellow;
    green += colour == LightColour::kGreen;
    dark += colour == LightColour::kDark;
    const bool lit = colour != LightColour::kDark;
    if (last_lit && *last_lit != lit) ++changes;
    last_lit = lit;
  }
  // Ten readings span about a second, one cycle of a flashing lamp: two changes in them (lit,
  // dark, lit or the reverse) start the verdict, which holds until a second without dark.
  const bool alternating = changes >= 2 && dark >= 2;
  if (alternating && red >= 2 && !yellow && !green) flashing_ = Meaning::kFlashingRed;
  if (alternating && yellow >= 2 && !red && !green) flashing_ = Meaning::kFlashingYellow;
  if (green || (dark == 0 && (red || yellow))) flashing_ = Meaning::kUnknown;

  if (reading.colour != sim_world::LightColour::kDark && reading.colour != phase_) {
    phase_ = reading.colour;
    phase_start_ = t;
  }
}

LightHistory::Meaning LightHistory::meaning(double t,
                                            const sim_world::TrafficLightSpec& plan) const {
  using sim_world::LightColour;
  bool fresh = false;
  for (const auto& reading : readings_) fresh |= t - reading.first < 0.5;
  if (flashing_ != Meaning::kUnknown) return flashing_;
  if (phase_ == LightColour::kDark) return Meaning::kUnknown;
  if (fresh) return phase_ == LightColour::kGreen ? Meaning::kGo : Meaning::kStop;
  // Out of view: the plan's phases from the last change seen (green, yellow, red, green, ...).
  const LightColour order[3] = {LightColour::kGreen, LightColour::kYellow, LightColour::kRed};
  const double length[3] = {plan.green_s, plan.yellow_s, plan.red_s};
  int k = phase_ == LightColour::kGreen ? 0 : phase_ == LightColour::kYellow ? 1 : 2;
  double elapsed = t - phase_start_;
  for (int guard = 0; guard < 30 && elapsed >= length[k]; ++guard) {
    elapsed -= length[k];
    k = (k + 1) % 3;
  }
  return order[k] == LightColour::kGreen ? Meaning::kGo : Meaning::kStop;
}

const char* LightHistory::describe(Meaning meaning) {
  switch (meaning) {
    case Meaning::kGo:
      return "green";
    case Meaning::kStop:
      return "red or yellow";
    case Meaning::kFlashingRed:
      return "flashing red";
    case Meaning::kFlashingYellow:
      return "flashing yellow";
    case Meaning::kUnknown:
      break;
  }
  return "not read yet";
}

}  // namespace zeus::reference::process
