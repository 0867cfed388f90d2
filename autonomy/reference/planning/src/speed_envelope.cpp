// plan_speed: the lower envelope of lines in (s, v^2), cut into constant-acceleration pieces.
#include <algorithm>
#include <cmath>
#include <limits>

#include "zeus/reference/planning/velocity_planner.hpp"

namespace zeus::reference {
namespace {

// v^2(s) = v2 + slope * (s - at), on [lo, hi]. slope = 2 * acceleration.
struct Line {
  double lo, hi;
  double at, v2, slope;
  double operator()(double s) const { return v2 + slope * (s - at); }
};

double envelope(const std::vector<Line>& lines, double s, const Line** which = nullptr) {
  double best = std::numeric_limits<double>::infinity();
  for (const Line& l : lines) {
    if (s < l.lo - 1e-12 || s > l.hi + 1e-12) continue;
    const double v = l(s);
    if (v < best) {
      best = v;
      if (which) *which = &l;
    }
  }
  return best;
}

double limit_at(const VelocityPlannerConfig& c, const std::vector<SpeedLimitZone>& zones,
                double s) {
  double l = c.max_speed;
  for (const SpeedLimitZone& z : zones)
    if (s >= z.s_begin && s < z.s_end) l = std::min(l, z.limit);
  return std::max(l, 0.0);
}

}  // namespace

SpeedProfile plan_speed(const VelocityPlannerConfig& c, double s0, double v0, double end_s,
                        bool stop_at_end, const std::vector<SpeedLimitZone>& zones) {
  v0 = std::max(v0, 0.0);
  end_s = std::max(end_s, s0);
  if (end_s - s0 < 1e-6) {
    // At (or past) the stop point: brake as hard as planned braking goes.
    if (stop_at_end && v0 > 0) return SpeedProfile({{s0, v0, -c.max_decel, v0 / c.max_decel}});
    return SpeedProfile({{s0, v0, 0, 0}});
  }
  const double acc2 = 2 * c.comfort_accel;

  // The limit as flat intervals between the zones' edges.
  std::vector<double> edges{s0, end_s};
  for (const SpeedLimitZone& z : zones)
    for (double e : {z.s_begin, z.s_end})
      if (e > s0 && e < end_s) edges.push_back(e);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  // Braking for the stop: comfortable if that suffices, harder (up to max_decel) if not.
  double stop_decel = c.comfort_decel;
  if (stop_at_end)
    stop_decel = std::clamp(v0 * v0 / (2 * (end_s - s0)), c.comfort_decel, c.max_decel);
  const double dec2 = 2 * c.comfort_decel;
  // A limit ahead that comfortable braking no longer meets (it was posted late: a person seen
  // at the edge of the sensor's range) is braked into harder, up to max_decel, so the car is
  // at the limit where it begins.
  double zone_decel = c.comfort_decel;
  for (const SpeedLimitZone& z : zones)
    if (z.s_begin > s0 && z.s_begin < end_s && z.limit < v0 && z.s_end > z.s_begin)
      zone_decel = std::max(zone_decel, (v0 * v0 - z.limit * z.limit) / (2 * (z.s_begin - s0)));
  zone_decel = std::min(zone_decel, c.max_decel);

  std::vector<Line> lines;
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    const double b = edges[i], e = edges[i + 1];
    const double l2 = std::pow(limit_at(c, zones, 0.5 * (b + e)), 2);
    lines.push_back({b, e, b, l2, 0});
    if (b > s0) lines.push_back({s0, b, b, l2, -dec2});       // brake into the interval
    if (e < end_s) lines.push_back({e, end_s, e, l2, acc2});  // speed up after it
  }
  if (stop_at_end) lines.push_back({s0, end_s, end_s, 0, -2 * stop_decel});

  // The start: speeding up from v0 when below the envelope, else braking from v0 until it
  // meets the envelope (the car is faster than a limit allows).
  if (v0 * v0 <= envelope(lines, s0) + 1e-9) {
    lines.push_back({s0, end_s, s0, v0 * v0, acc2});
  } else {
    const Line brake{s0, end_s, s0, v0 * v0, -2 * std::max(stop_decel, zone_decel)};
    double prev = s0, meet = end_s;
    for (double s = s0; s <= end_s; s += 0.05) {
      if (brake(s) <= envelope(lines, s)) {
        double lo = prev, hi = s;
        for (int i = 0; i < 50; ++i) {
          const double mid = 0.5 * (lo + hi);
          (brake(mid) <= envelope(lines, mid) ? hi : lo) = mid;
        }
        meet = hi;
        break;
      }
      prev = s;
    }
    for (Line& l : lines) l.lo = std::max(l.lo, meet);
    lines.erase(
        std::remove_if(lines.begin(), lines.end(), [](const Line& l) { return l.lo > l.hi; }),
        lines.end());
    lines.push_back({s0, meet, s0, v0 * v0, brake.slope});
  }

  // Breakpoints: every domain end and every crossing of two lines.
  std::vector<double> cuts{s0, end_s};
  for (std::size_t i = 0; i < lines.size(); ++i) {
    cuts.push_back(lines[i].lo);
    cuts.push_back(lines[i].hi);
    for (std::size_t j = i + 1; j < lines.size(); ++j) {
      const Line& a = lines[i];
      const Line& b = lines[j];
      if (std::abs(a.slope - b.slope) < 1e-12) continue;
      const double s = (b(0) - a(0)) / (a.slope - b.slope);
      if (s > std::max(a.lo, b.lo) && s < std::min(a.hi, b.hi)) cuts.push_back(s);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end(),
                         [](double a, double b) { return std::abs(a - b) < 1e-9; }),
             cuts.end());

  std::vector<SpeedPiece> pieces;
  double v_here = v0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i], b = cuts[i + 1];
    if (a < s0 || b > end_s + 1e-9) continue;
    const Line* line = nullptr;
    envelope(lines, 0.5 * (a + b), &line);
    if (!line) break;
    const double accel = line->slope / 2;
    const double v_end = std::sqrt(std::max(0.0, (*line)(b)));
    double duration;
    if (std::abs(accel) < 1e-12) {
      if (v_here < 1e-9) break;
      duration = (b - a) / v_here;
    } else {
      duration = (v_end - v_here) / accel;
    }
    duration = std::max(duration, 0.0);
    if (!pieces.empty() && std::abs(pieces.back().accel - accel) < 1e-12) {
      pieces.back().duration += duration;
    } else {
      pieces.push_back({a, v_here, accel, duration});
    }
    // Continue exactly from the piece's own end so pieces join to rounding.
    const Kinematics end = piece_end(pieces.back());
    v_here = std::max(0.0, end.v);
    if (v_here < 1e-9 && accel < 0) break;  // at rest: the stop
  }
  // Re-anchor each piece on its predecessor's end (durations were found per interval).
  for (std::size_t i = 1; i < pieces.size(); ++i) {
    const Kinematics end = piece_end(pieces[i - 1]);
    pieces[i].s0 = end.s;
    pieces[i].v0 = std::max(0.0, end.v);
  }
  if (pieces.empty()) pieces.push_back({s0, v0, 0, 0});
  return SpeedProfile(std::move(pieces));
}

}  // namespace zeus::reference
