#include "zeus/sim_world/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zeus::sim_world {
namespace {

// Slab test in the box's own frame; returns the entry distance and the entry face's normal
// (local axis index and sign).
std::optional<std::pair<double, Vec3>> slab(Vec3 o, Vec3 d, Vec3 half, double max_t) {
  const double oo[3] = {o.x, o.y, o.z}, dd[3] = {d.x, d.y, d.z}, hh[3] = {half.x, half.y, half.z};
  double t_near = 0, t_far = max_t;
  int axis_near = -1;
  double sign_near = 0;
  for (int axis = 0; axis < 3; ++axis) {
    if (std::fabs(dd[axis]) < 1e-12) {
      if (oo[axis] < -hh[axis] || oo[axis] > hh[axis]) return std::nullopt;
      continue;
    }
    double t0 = (-hh[axis] - oo[axis]) / dd[axis], t1 = (hh[axis] - oo[axis]) / dd[axis];
    double sign = -1;  // entering through the -h face
    if (t0 > t1) {
      std::swap(t0, t1);
      sign = 1;
    }
    if (t0 > t_near) {
      t_near = t0;
      axis_near = axis;
      sign_near = sign;
    }
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return std::nullopt;
  }
  if (axis_near < 0) return std::nullopt;  // origin inside the box: sensors never are
  Vec3 n{};
  (axis_near == 0 ? n.x : axis_near == 1 ? n.y : n.z) = sign_near;
  return std::pair{t_near, n};
}

Vec3 to_local(const Pose& pose, Vec3 world_point) {
  const Vec3 p = world_point - pose.t;
  return {pose.r[0][0] * p.x + pose.r[1][0] * p.y + pose.r[2][0] * p.z,
          pose.r[0][1] * p.x + pose.r[1][1] * p.y + pose.r[2][1] * p.z,
          pose.r[0][2] * p.x + pose.r[1][2] * p.y + pose.r[2][2] * p.z};
}
Vec3 to_local_direction(const Pose& pose, Vec3 d) {
  return {pose.r[0][0] * d.x + pose.r[1][0] * d.y + pose.r[2][0] * d.z,
          pose.r[0][1] * d.x + pose.r[1][1] * d.y + pose.r[2][1] * d.z,
          pose.r[0][2] * d.x + pose.r[1][2] * d.y + pose.r[2][2] * d.z};
}

void keep_nearest(std::optional<Hit>& best, std::optional<Hit> candidate) {
  if (candidate && (!best || candidate->distance_m < best->distance_m)) best = candidate;
}

}  // namespace

std::vector<Vec3> Checkerboard::inner_corners() const {
  std::vector<Vec3> out;
  for (int r = 1; r < rows; ++r)
    for (int c = 1; c < columns; ++c) out.push_back(pose.apply({c * square_m, r * square_m, 0}));
  return out;
}

Material Checkerboard::material_at(double x, double y) const {
  if (x < 0 || y < 0 || x >= columns * square_m || y >= rows * square_m)
    return materials::kBoardWhite;
  const int c = static_cast<int>(x / square_m), r = static_cast<int>(y / square_m);
  return (c + r) % 2 == 0 ? materials::kBoardBlack : materials::kBoardWhite;
}

namespace intersect {

bool inside(const Marking& marking, Vec2 p) {
  const std::array<Vec2, 4>& quad = marking.corners;
  for (int i = 0; i < 4; ++i) {
    const Vec2 a = quad[i], b = quad[(i + 1) % 4];
    if ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) < 0) return false;
  }
  return true;
}

std::optional<double> ground_distance(Vec3 o, Vec3 d, double max_t) {
  if (d.z >= -1e-12 || o.z <= 0) return std::nullopt;
  const double t = -o.z / d.z;
  if (t > max_t) return std::nullopt;
  return t;
}

Vec2 ground_point(Vec3 o, Vec3 d, double t) {
  return {o.x + d.x * t, o.y + d.y * t};
}

Material ground_material(const Scene& scene, Vec2 p) {
  for (const Marking& m : scene.markings)
    if (inside(m, p)) return m.material;
  return scene.ground;
}

std::optional<Hit> ground(const Scene& scene, Vec3 o, Vec3 d, double max_t) {
  const std::optional<double> t = ground_distance(o, d, max_t);
  if (!t) return std::nullopt;
  return Hit{*t, {0, 0, 1}, ground_material(scene, ground_point(o, d, *t))};
}

std::optional<Hit> box(const Box& b, Vec3 o, Vec3 d, double max_t) {
  const auto entry = slab(to_local(b.pose, o), to_local_direction(b.pose, d), b.half_extent, max_t);
  if (!entry) return std::nullopt;
  return Hit{entry->first, b.pose.rotate(entry->second), b.material};
}

std::optional<Hit> cylinder(const Cylinder& c, Vec3 o, Vec3 d, double max_t) {
  // Side: |(o + t d - centre)_xy| = r; caps: z = z1 (seen from above) or z0.
  std::optional<Hit> best;
  const double ox = o.x - c.centre.x, oy = o.y - c.centre.y;
  const double a = d.x * d.x + d.y * d.y;
  if (a > 1e-12) {
    const double b = ox * d.x + oy * d.y;
    const double k = ox * ox + oy * oy - c.radius * c.radius;
    const double disc = b * b - a * k;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / a;
      const double z = o.z + d.z * t;
      if (t > 0 && t <= max_t && z >= c.z0 && z <= c.z1)
        best = Hit{t, {(ox + d.x * t) / c.radius, (oy + d.y * t) / c.radius, 0}, c.material};
    }
  }
  for (const double cap : {c.z1, c.z0}) {
    if (std::fabs(d.z) < 1e-12) break;
    const double t = (cap - o.z) / d.z;
    if (t <= 0 || t > max_t) continue;
    const double x = ox + d.x * t, y = oy + d.y * t;
    if (x * x + y * y <= c.radius * c.radius)
      keep_nearest(best, Hit{t, {0, 0, d.z < 0 ? 1.0 : -1.0}, c.material});
  }
  return best;
}

std::optional<Hit> board(const Checkerboard& b, Vec3 o, Vec3 d, double max_t) {
  const double w = b.columns * b.square_m, h = b.rows * b.square_m;
  Box slab_box;
  slab_box.half_extent = {w / 2 + b.margin_m, h / 2 + b.margin_m, b.thickness_m / 2};
  // The box's centre sits behind the face plane (local z = 0) by half the thickness.
  slab_box.pose = b.pose * Pose::from_xyz_rpy({w / 2, h / 2, b.thickness_m / 2}, 0, 0, 0);
  slab_box.material = materials::kBoardWhite;
  std::optional<Hit> hit = box(slab_box, o, d, max_t);
  if (!hit) return hit;
  const Vec3 local = to_local(b.pose, o + d * hit->distance_m);
  if (std::fabs(local.z) < 1e-6) hit->material = b.material_at(local.x, local.y);
  return hit;
}

}  // namespace intersect

std::optional<Hit> BruteForceCaster::cast(Vec3 o, Vec3 d, double max_range_m) const {
  std::optional<Hit> best = intersect::ground(scene_, o, d, max_range_m);
  auto limit = [&] { return best ? best->distance_m : max_range_m; };
  for (const Box& b : scene_.boxes) keep_nearest(best, intersect::box(b, o, d, limit()));
  for (const Cylinder& c : scene_.cylinders)
    keep_nearest(best, intersect::cylinder(c, o, d, limit()));
  for (const Checkerboard& b : scene_.boards)
    keep_nearest(best, intersect::board(b, o, d, limit()));
  return best;
}

void GridCaster::CellIndex::build(const std::vector<Rect>& rects, double cell) {
  cell_m = cell;
  start.clear();
  items.clear();
  if (rects.empty()) return;
  double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
  x0 = y0 = std::numeric_limits<double>::infinity();
  for (const Rect& r : rects) {
    x0 = std::min(x0, r.x0);
    y0 = std::min(y0, r.y0);
    x1 = std::max(x1, r.x1);
    y1 = std::max(y1, r.y1);
  }
  nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / cell_m)));
  ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / cell_m)));
  // Two passes over the footprints: count per cell, then fill, so each cell's items are
  // consecutive and in increasing order.
  const std::size_t cells = static_cast<std::size_t>(nx) * ny;
  std::vector<std::uint32_t> count(cells + 1, 0);
  auto for_cells = [&](const Rect& r, auto&& f) {
    const int cx0 = std::clamp(static_cast<int>((r.x0 - x0) / cell_m), 0, nx - 1);
    const int cx1 = std::clamp(static_cast<int>((r.x1 - x0) / cell_m), 0, nx - 1);
    const int cy0 = std::clamp(static_cast<int>((r.y0 - y0) / cell_m), 0, ny - 1);
    const int cy1 = std::clamp(static_cast<int>((r.y1 - y0) / cell_m), 0, ny - 1);
    for (int cy = cy0; cy <= cy1; ++cy)
      for (int cx = cx0; cx <= cx1; ++cx) f(static_cast<std::size_t>(cy) * nx + cx);
  };
  for (const Rect& r : rects) for_cells(r, [&](std::size_t c) { ++count[c + 1]; });
  start.assign(cells + 1, 0);
  for (std::size_t c = 0; c < cells; ++c) start[c + 1] = start[c] + count[c + 1];
  items.resize(start[cells]);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::uint32_t i = 0; i < rects.size(); ++i)
    for_cells(rects[i], [&](std::size_t c) { items[fill[c]++] = i; });
}

GridCaster::GridCaster(const Scene& scene, double cell_m, double marking_cell_m) : scene_(scene) {
  // Footprints (x-y bounding rectangles) of every solid, and the highest point of them all.
  std::vector<Rect> rects;
  top_z_ = -std::numeric_limits<double>::infinity();
  auto corners_rect = [&](const Pose& pose, Vec3 lo, Vec3 hi) {
    Rect r{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (int i = 0; i < 8; ++i) {
      const Vec3 p = pose.apply({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
      r = {std::min(r.x0, p.x), std::min(r.y0, p.y), std::max(r.x1, p.x), std::max(r.y1, p.y)};
      top_z_ = std::max(top_z_, p.z);
    }
    return r;
  };
  for (const Box& b : scene.boxes)
    rects.push_back(corners_rect(b.pose, b.half_extent * -1.0, b.half_extent));
  for (const Cylinder& c : scene.cylinders) {
    rects.push_back({c.centre.x - c.radius, c.centre.y - c.radius, c.centre.x + c.radius,
                     c.centre.y + c.radius});
    top_z_ = std::max(top_z_, c.z1);
  }
  for (const Checkerboard& b : scene.boards)
    rects.push_back(corners_rect(
        b.pose, {-b.margin_m, -b.margin_m, 0},
        {b.columns * b.square_m + b.margin_m, b.rows * b.square_m + b.margin_m, b.thickness_m}));
  solids_.build(rects, cell_m);
  // A little above the top, so a hit on the topmost face is never cut off by rounding.
  top_z_ += 1e-6;
  rects.clear();
  for (const Marking& m : scene.markings) {
    Rect r{m.corners[0].x, m.corners[0].y, m.corners[0].x, m.corners[0].y};
    for (const Vec2& c : m.corners)
      r = {std::min(r.x0, c.x), std::min(r.y0, c.y), std::max(r.x1, c.x), std::max(r.y1, c.y)};
    rects.push_back(r);
  }
  markings_.build(rects, marking_cell_m);
}

Material GridCaster::ground_material(Vec2 p) const {
  // A marking contains p only if its footprint does. Cells are found by the same monotone
  // expression for footprints and points, so p's cell lists every marking that can contain
  // it, in scene order: the first that does is the one a scan of all markings finds.
  const CellIndex& g = markings_;
  if (g.empty() || !(p.x >= g.x0 && p.y >= g.y0 && p.x <= g.x0 + g.nx * g.cell_m &&
                     p.y <= g.y0 + g.ny * g.cell_m))
    return scene_.ground;
  const int cx = std::clamp(static_cast<int>((p.x - g.x0) / g.cell_m), 0, g.nx - 1);
  const int cy = std::clamp(static_cast<int>((p.y - g.y0) / g.cell_m), 0, g.ny - 1);
  const std::size_t c = static_cast<std::size_t>(cy) * g.nx + cx;
  for (std::uint32_t k = g.start[c]; k < g.start[c + 1]; ++k) {
    const Marking& m = scene_.markings[g.items[k]];
    if (intersect::inside(m, p)) return m.material;
  }
  return scene_.ground;
}

std::optional<Hit> GridCaster::cast(Vec3 o, Vec3 d, double max_range_m) const {
  const std::optional<double> ground_t = intersect::ground_distance(o, d, max_range_m);
  const double ground_limit = ground_t ? *ground_t : max_range_m;
  std::optional<Hit> best;
  auto limit = [&] { return best ? best->distance_m : ground_limit; };
  const std::size_t n_boxes = scene_.boxes.size(), n_cyl = scene_.cylinders.size();
  auto test = [&](std::uint32_t i) {
    std::optional<Hit> hit;
    if (i < n_boxes)
      hit = intersect::box(scene_.boxes[i], o, d, limit());
    else if (i < n_boxes + n_cyl)
      hit = intersect::cylinder(scene_.cylinders[i - n_boxes], o, d, limit());
    else
      hit = intersect::board(scene_.boards[i - n_boxes - n_cyl], o, d, limit());
    // Only a nearer hit replaces one found before; the ground wins a tie (BruteForceCaster
    // takes it as its first candidate).
    if (hit && (!(best || ground_t) || hit->distance_m < limit())) best = hit;
  };
  walk_solids(o, d, ground_limit, test, limit);
  if (best) return best;
  if (!ground_t) return std::nullopt;
  return Hit{*ground_t, {0, 0, 1}, ground_material(intersect::ground_point(o, d, *ground_t))};
}

template <typename Test, typename Limit>
void GridCaster::walk_solids(Vec3 o, Vec3 d, double max_t, Test&& test, Limit&& limit) const {
  const CellIndex& g = solids_;
  if (g.empty()) return;
  // Clip the ray to the band of heights solids occupy, and its 2D footprint to the grid,
  // then walk cells in order of distance.
  double t_enter = 0, t_exit = max_t;
  if (std::fabs(d.z) < 1e-12) {
    if (o.z > top_z_) return;
  } else if (d.z > 0) {
    t_exit = std::min(t_exit, (top_z_ - o.z) / d.z);
  } else if (o.z > top_z_) {
    t_enter = (top_z_ - o.z) / d.z;
  }
  const double dx = d.x, dy = d.y;
  const double gx1 = g.x0 + g.nx * g.cell_m, gy1 = g.y0 + g.ny * g.cell_m;
  const double oo[2] = {o.x, o.y}, dd[2] = {dx, dy}, lo[2] = {g.x0, g.y0}, hi[2] = {gx1, gy1};
  for (int axis = 0; axis < 2; ++axis) {
    if (std::fabs(dd[axis]) < 1e-12) {
      if (oo[axis] < lo[axis] || oo[axis] > hi[axis]) return;
      continue;
    }
    double t0 = (lo[axis] - oo[axis]) / dd[axis], t1 = (hi[axis] - oo[axis]) / dd[axis];
    if (t0 > t1) std::swap(t0, t1);
    t_enter = std::max(t_enter, t0);
    t_exit = std::min(t_exit, t1);
  }
  if (t_enter > t_exit) return;
  const double cell = g.cell_m;
  const double px = o.x + dx * t_enter, py = o.y + dy * t_enter;
  int cx = std::clamp(static_cast<int>((px - g.x0) / cell), 0, g.nx - 1);
  int cy = std::clamp(static_cast<int>((py - g.y0) / cell), 0, g.ny - 1);
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double delta_x = std::fabs(dx) > 1e-12 ? cell / std::fabs(dx) : inf;
  const double delta_y = std::fabs(dy) > 1e-12 ? cell / std::fabs(dy) : inf;
  double next_x = std::fabs(dx) > 1e-12 ? (g.x0 + (cx + (dx > 0 ? 1 : 0)) * cell - o.x) / dx : inf;
  double next_y = std::fabs(dy) > 1e-12 ? (g.y0 + (cy + (dy > 0 ? 1 : 0)) * cell - o.y) / dy : inf;
  while (true) {
    const std::size_t c = static_cast<std::size_t>(cy) * g.nx + cx;
    for (std::uint32_t k = g.start[c]; k < g.start[c + 1]; ++k) test(g.items[k]);
    const double cell_exit = std::min(next_x, next_y);
    if (cell_exit >= limit() || cell_exit >= t_exit) break;
    if (next_x < next_y) {
      cx += step_x;
      next_x += delta_x;
      if (cx < 0 || cx >= g.nx) break;
    } else {
      cy += step_y;
      next_y += delta_y;
      if (cy < 0 || cy >= g.ny) break;
    }
  }
}

}  // namespace zeus::sim_world
