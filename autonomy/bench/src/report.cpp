#include "zeus/bench/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "zeus/sim_world/map.hpp"

namespace zeus::bench {

namespace {

// zeusd's mode at truth time t, from the recorded mode changes.
std::string mode_at(const std::vector<Event>& events, double t) {
  std::string mode = "STANDBY";
  for (const auto& e : events) {
    if (e.t_s > t) break;
    if (e.kind == "STANDBY" || e.kind == "ARMED" || e.kind == "ENGAGED" || e.kind == "SAFE_STOP" ||
        e.kind == "FAULT")
      mode = e.kind;
  }
  return mode;
}

cv::Scalar mode_colour(const std::string& mode) {
  if (mode == "ENGAGED") return {40, 170, 40};
  if (mode == "SAFE_STOP") return {0, 140, 255};
  if (mode == "FAULT") return {0, 0, 220};
  if (mode == "ARMED") return {200, 140, 0};
  return {120, 120, 120};
}

}  // namespace

std::vector<std::string> summarize(const Observer& o, const RunFacts& facts,
                                   const std::filesystem::path& json_path) {
  std::vector<std::string> lines;
  const double length = o.route().length_m();
  const auto faults = o.faults();
  std::string fault_text;
  for (const auto& f : faults) fault_text += (fault_text.empty() ? "" : ", ") + f;
  const auto status = o.status();
  int mode_changes = 0;
  for (const auto& e : o.events()) {
    if (e.kind != "fault" && e.kind != "exit") ++mode_changes;
  }
  lines.push_back(fmt::format("{:<24} {:.1f} s ({})", "run", facts.duration_s, facts.stop_cause));
  lines.push_back(fmt::format(
      "{:<24} {:.1f} / {:.1f} m ({:.0f} %){}", "route progress", o.progress_m(), length,
      length > 0 ? 100 * o.progress_m() / length : 0.0, facts.route_complete ? ", complete" : ""));
  lines.push_back(fmt::format("{:<24} {:.1f} m, top speed {:.2f} m/s", "driven", o.distance_m(),
                              o.max_speed_mps()));
  lines.push_back(fmt::format("{:<24} {:.0f} of {:.0f} s ({:.0f} %)", "zeusd ENGAGED",
                              o.engaged_s(), o.observed_s(),
                              o.observed_s() > 0 ? 100 * o.engaged_s() / o.observed_s() : 0.0));
  lines.push_back(fmt::format("{:<24} {}", "mode changes", mode_changes));
  lines.push_back(
      fmt::format("{:<24} {}", "faults seen", fault_text.empty() ? "none" : fault_text));
  if (status) {
    lines.push_back(fmt::format("{:<24} {} accepted, {} clamp events, {} deadlines missed",
                                "commands", status->commands_accepted, status->clamp_events,
                                status->deadline_missed));
  }
  lines.push_back(fmt::format("{:<24} {}", "autonomy client", facts.client_result));
  for (const auto& f : facts.child_failures) lines.push_back(fmt::format("{:<24} {}", "died", f));
  if (const auto& l = facts.lockstep) {
    lines.push_back(fmt::format(
        "{:<24} {:.2f} ({:.1f} simulated s in {:.1f} s of zeus-sim's work; "
        "slowest step {:.0f} ms, {:.1f} s behind the wall clock at most){}",
        "real-time factor", l->real_time_factor(), l->sim_s, l->work_s, 1e3 * l->slowest_step_s,
        l->behind_s, l->problem.empty() ? "" : "; last step problem: " + l->problem));
    lines.push_back(fmt::format(
        "{:<24} LIDAR {:.1f} s ({:.2f} M rays/s of casting, {} packets), camera {:.1f} s ({} "
        "frames), car {:.1f} s, GNSS {:.1f} s",
        "zeus-sim's work", l->lidar_s, l->rays_per_lidar_s() * 1e-6, l->lidar_packets, l->camera_s,
        l->camera_frames, l->vehicle_s, l->gnss_s));
  }
  const auto& judge = o.judge();
  if (judge) {
    lines.push_back(fmt::format("{:<24} {}", "judge",
                                o.judge_final()
                                    ? "zeus-sim's final verdict"
                                    : "zeus-sim's last running verdict (no final one)"));
    std::istringstream table(sim_world::summary_table(*judge));
    for (std::string row; std::getline(table, row);) {
      if (!row.empty() && row != "judge summary") lines.push_back(row);
    }
  } else {
    lines.push_back(fmt::format("{:<24} {}", "judge", "none (zeus-sim did not answer)"));
  }

  nlohmann::json j{{"duration_s", facts.duration_s},
                   {"stop_cause", facts.stop_cause},
                   {"route_length_m", length},
                   {"route_progress_m", o.progress_m()},
                   {"route_complete", facts.route_complete},
                   {"distance_m", o.distance_m()},
                   {"max_speed_mps", o.max_speed_mps()},
                   {"engaged_s", o.engaged_s()},
                   {"observed_s", o.observed_s()},
                   {"mode_changes", mode_changes},
                   {"faults", std::vector<std::string>(faults.begin(), faults.end())},
                   {"client", facts.client_result},
                   {"child_failures", facts.child_failures},
                   {"commands_accepted", status ? status->commands_accepted : 0},
                   {"commander", status ? status->commander_name : ""},
                   {"judge", judge ? nlohmann::json::parse(sim_world::to_json(*judge))
                                   : nlohmann::json(nullptr)},
                   {"judge_final", o.judge_final()}};
  if (const auto& l = facts.lockstep) {
    j["lockstep"] = {{"sim_s", l->sim_s},
                     {"work_s", l->work_s},
                     {"real_time_factor", l->real_time_factor()},
                     {"vehicle_s", l->vehicle_s},
                     {"gnss_s", l->gnss_s},
                     {"lidar_s", l->lidar_s},
                     {"camera_s", l->camera_s},
                     {"lidar_rays", l->lidar_rays},
                     {"lidar_rays_per_s", l->rays_per_lidar_s()},
                     {"lidar_packets", l->lidar_packets},
                     {"camera_frames", l->camera_frames},
                     {"slowest_step_s", l->slowest_step_s},
                     {"behind_s", l->behind_s},
                     {"steps", l->steps}};
  }
  std::ofstream(json_path) << j.dump(2) << '\n';
  return lines;
}

bool plot_run(const Observer& o, const std::optional<std::filesystem::path>& map_path,
              const std::filesystem::path& png, std::string& problem) {
  const auto& route = o.route();
  std::optional<sim_world::Map> map;
  if (map_path) {
    try {
      map = sim_world::load_map(*map_path);
    } catch (const std::exception& e) {
      problem = fmt::format("map not drawn: {}", e.what());
    }
  }
  // The map's ENU frame and the route's share an origin only when the route names the map's;
  // otherwise shift the map by the difference of the two origins.
  double shift_x = 0, shift_y = 0;
  if (map) {
    const auto p = route.to_enu({map->origin.lat_deg, map->origin.lon_deg, map->origin.alt_hae_m});
    shift_x = p.x;
    shift_y = p.y;
  }
  // The view: the route and the driven path, with 30 m around them.
  double min_x = 1e18, max_x = -1e18, min_y = 1e18, max_y = -1e18;
  const auto grow = [&](double x, double y) {
    min_x = std::min(min_x, x), max_x = std::max(max_x, x);
    min_y = std::min(min_y, y), max_y = std::max(max_y, y);
  };
  for (const auto& p : route.points()) grow(p.x, p.y);
  for (const auto& s : o.trail()) grow(s.x, s.y);
  min_x -= 30, max_x += 30, min_y -= 30, max_y += 30;
  const double scale = std::min(6.0, 1600.0 / std::max(max_x - min_x, max_y - min_y));
  const int width = static_cast<int>((max_x - min_x) * scale),
            height = static_cast<int>((max_y - min_y) * scale) + 60;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(235, 240, 235));
  const auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround((x - min_x) * scale)),
                     static_cast<int>(std::lround((max_y - y) * scale)) + 60);
  };
  const auto polyline = [&](const std::vector<sim_world::Vec2>& pts, cv::Scalar colour,
                            int thickness) {
    std::vector<cv::Point> line;
    for (const auto& p : pts) line.push_back(px(p.x + shift_x, p.y + shift_y));
    if (line.size() > 1) cv::polylines(image, line, false, colour, thickness, cv::LINE_AA);
  };
  if (map) {
    for (const auto& lot : map->parking_lots) polyline(lot.outline, {160, 160, 160}, 2);
    for (const auto& road : map->roads)
      polyline(road.centre, road.tunnel ? cv::Scalar(110, 110, 110) : cv::Scalar(150, 150, 150),
               std::max(1, static_cast<int>(road.width_m * scale)));
    for (const auto& road : map->roads) polyline(road.centre, {0, 210, 230}, 1);
    for (const auto& c : map->crosswalks) {
      const sim_world::Vec2 across{-c.along.y, c.along.x};
      for (double d = -c.length_m / 2; d <= c.length_m / 2; d += 1.0) {
        polyline({{c.centre.x + across.x * d - c.along.x * c.width_m / 2,
                   c.centre.y + across.y * d - c.along.y * c.width_m / 2},
                  {c.centre.x + across.x * d + c.along.x * c.width_m / 2,
                   c.centre.y + across.y * d + c.along.y * c.width_m / 2}},
                 {255, 255, 255}, 2);
      }
    }
    for (const auto& s : map->stop_lines) polyline({s.a, s.b}, {255, 255, 255}, 3);
    for (const auto& s : map->stop_signs)
      cv::circle(image, px(s.position.x + shift_x, s.position.y + shift_y), 5, {0, 0, 200},
                 cv::FILLED, cv::LINE_AA);
    for (const auto& l : map->lights) {
      cv::circle(image, px(l.position.x + shift_x, l.position.y + shift_y), 5, {30, 30, 30},
                 cv::FILLED, cv::LINE_AA);
      cv::circle(image, px(l.position.x + shift_x, l.position.y + shift_y), 2, {0, 200, 255},
                 cv::FILLED, cv::LINE_AA);
    }
  }
  std::vector<cv::Point> route_px;
  for (const auto& p : route.points()) route_px.push_back(px(p.x, p.y));
  cv::polylines(image, route_px, false, {200, 90, 20}, 2, cv::LINE_AA);
  cv::circle(image, route_px.front(), 6, {200, 90, 20}, 2, cv::LINE_AA);
  cv::drawMarker(image, route_px.back(), {200, 90, 20}, cv::MARKER_SQUARE, 12, 2);

  const auto events = o.events();
  const auto& trail = o.trail();
  for (std::size_t i = 1; i < trail.size(); ++i) {
    cv::line(image, px(trail[i - 1].x, trail[i - 1].y), px(trail[i].x, trail[i].y),
             mode_colour(mode_at(events, trail[i].t_s)), 3, cv::LINE_AA);
  }
  // Each event where the car was at that time.
  int label_row = 0;
  for (const auto& e : events) {
    if (trail.empty()) break;
    const auto it = std::lower_bound(trail.begin(), trail.end(), e.t_s,
                                     [](const TruthSample& s, double t) { return s.t_s < t; });
    const auto& s = it == trail.end() ? trail.back() : *it;
    const cv::Point at = px(s.x, s.y);
    const auto colour =
        e.kind == "fault" || (e.kind == "exit" && e.text.find("exit 0") == std::string::npos)
            ? cv::Scalar(0, 0, 220)
        : e.kind == "exit" ? cv::Scalar(60, 60, 60)
                           : mode_colour(e.kind);
    cv::drawMarker(image, at, colour,
                   e.kind == "fault" ? cv::MARKER_TILTED_CROSS : cv::MARKER_DIAMOND, 14, 2);
    const std::string label =
        fmt::format("{:.0f}s {}{}", e.t_s, e.kind, e.text.empty() ? "" : ": " + e.text);
    cv::putText(image, label, at + cv::Point(8, -8 + 14 * (label_row++ % 3)),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, colour, 1, cv::LINE_AA);
  }
  // The judge's events where they happened (the map's frame is the route's).
  if (o.judge()) {
    for (const auto& e : o.judge()->events) {
      const cv::Point at = px(e.position.x + shift_x, e.position.y + shift_y);
      const bool good = e.kind == "stop" || e.kind == "route_completed" || e.kind == "light_passed";
      const cv::Scalar colour = good ? cv::Scalar(40, 140, 40) : cv::Scalar(160, 0, 160);
      cv::drawMarker(image, at, colour, good ? cv::MARKER_TRIANGLE_UP : cv::MARKER_STAR, 14, 2);
      cv::putText(image, fmt::format("{:.0f}s {}", e.t_s, e.kind),
                  at + cv::Point(8, 18 + 14 * (label_row++ % 3)), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                  colour, 1, cv::LINE_AA);
    }
  }
  cv::rectangle(image, {0, 0}, {width, 56}, {255, 255, 255}, cv::FILLED);
  cv::putText(
      image,
      fmt::format("zeus bench: {} ({:.0f} m), driven {:.0f} m, progress {:.0f} %, engaged {:.0f} %",
                  route.source().empty()
                      ? "route"
                      : std::filesystem::path(route.source()).filename().string(),
                  route.length_m(), o.distance_m(),
                  route.length_m() > 0 ? 100 * o.progress_m() / route.length_m() : 0.0,
                  o.observed_s() > 0 ? 100 * o.engaged_s() / o.observed_s() : 0.0),
      {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
  int x = 8;
  for (const auto& [name, colour] :
       std::vector<std::pair<std::string, cv::Scalar>>{{"route", {200, 90, 20}},
                                                       {"ENGAGED", mode_colour("ENGAGED")},
                                                       {"ARMED", mode_colour("ARMED")},
                                                       {"STANDBY", mode_colour("STANDBY")},
                                                       {"SAFE_STOP", mode_colour("SAFE_STOP")},
                                                       {"FAULT", mode_colour("FAULT")},
                                                       {"judge event", {160, 0, 160}}}) {
    cv::line(image, {x, 42}, {x + 20, 42}, colour, 3);
    cv::putText(image, name, {x + 24, 46}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1,
                cv::LINE_AA);
    x += 30 + 9 * static_cast<int>(name.size());
  }
  cv::putText(image, fmt::format("{:.0f} m", 20.0), {width - 60, 46}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
              {0, 0, 0}, 1);
  cv::line(image, {width - 70 - static_cast<int>(20 * scale), 42}, {width - 70, 42}, {0, 0, 0}, 2);
  try {
    if (!cv::imwrite(png.string(), image)) {
      problem = fmt::format("cannot write {}", png.string());
      return false;
    }
  } catch (const cv::Exception& e) {
    problem = fmt::format("cannot write {}: {}", png.string(), e.what());
    return false;
  }
  return true;
}

}  // namespace zeus::bench
