// What sensors see at one instant: the ground, flat markings on it, and solids (oriented boxes,
// vertical cylinders, checkerboard targets), each with a material. A Scene is a snapshot; the
// World (world.hpp) makes one for any time.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "zeus/sim_world/geometry.hpp"

namespace zeus::sim_world {

struct Material {
  std::uint8_t reflectivity = 50;                  // LIDAR intensity at normal incidence, 0..255
  std::array<std::uint8_t, 3> bgr{128, 128, 128};  // camera colour
};

namespace materials {
inline constexpr Material kAsphalt{12, {60, 60, 62}};
inline constexpr Material kWhitePaint{90, {235, 235, 235}};
inline constexpr Material kYellowPaint{80, {40, 200, 235}};
inline constexpr Material kConcrete{45, {170, 175, 175}};
inline constexpr Material kCarPaint{60, {150, 60, 30}};
inline constexpr Material kClothing{25, {80, 50, 120}};
inline constexpr Material kFur{15, {50, 90, 130}};
inline constexpr Material kMetal{70, {120, 120, 120}};
inline constexpr Material kSignRed{200, {30, 30, 200}};  // retro-reflective sheeting
inline constexpr Material kBoardWhite{180, {245, 245, 245}};
inline constexpr Material kBoardBlack{8, {15, 15, 15}};
inline constexpr Material kLampRed{150, {20, 20, 255}};
inline constexpr Material kLampYellow{150, {0, 210, 255}};
inline constexpr Material kLampGreen{150, {80, 255, 40}};
inline constexpr Material kLampDark{20, {35, 35, 35}};
}  // namespace materials

// A flat polygon painted on the ground (z = 0): lane lines, stop lines, crosswalk stripes.
struct Marking {
  std::array<Vec2, 4> corners;  // counter-clockwise
  Material material;
};

// An oriented box: `pose` maps box-local points (centred, axes along the edges) to the world.
struct Box {
  Pose pose;
  Vec3 half_extent{0.5, 0.5, 0.5};
  Material material;
};

// A vertical cylinder standing on z0.
struct Cylinder {
  Vec2 centre;
  double radius = 0.1;
  double z0 = 0, z1 = 1;
  Material material;
};

// A planar checkerboard: `pose` maps board-local points to the world; the board's pattern lies
// in its local x-y plane (x along columns, y along rows, from the outer corner of square (0,0)),
// its face towards local -z. Squares alternate starting with black at (0,0); a white margin of
// `margin_m` surrounds the pattern.
struct Checkerboard {
  Pose pose;
  int columns = 8, rows = 6;  // squares
  double square_m = 0.1;
  double margin_m = 0.05;
  double thickness_m = 0.01;
  // Inner corners ((columns-1) x (rows-1)) in the world frame, row by row.
  std::vector<Vec3> inner_corners() const;
  // Material at board-local (x, y) on the face.
  Material material_at(double x, double y) const;
};

struct Scene {
  Material ground = materials::kAsphalt;
  std::vector<Marking> markings;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Checkerboard> boards;
};

struct Hit {
  double distance_m = 0;  // along the unit ray direction
  Vec3 normal;            // unit, facing the ray
  Material material;
};

// Nearest surface along origin + t * direction (unit) with 0 < t <= max_range_m.
class RayCaster {
 public:
  virtual ~RayCaster() = default;
  virtual std::optional<Hit> cast(Vec3 origin, Vec3 direction, double max_range_m) const = 0;
};

// Tests every solid: the reference the accelerated caster is checked against.
class BruteForceCaster final : public RayCaster {
 public:
  explicit BruteForceCaster(const Scene& scene) : scene_(scene) {}
  std::optional<Hit> cast(Vec3 origin, Vec3 direction, double max_range_m) const override;

 private:
  const Scene& scene_;
};

// Uniform grids over the ground plane: one lists, per cell, the solids whose footprint overlaps
// it, the other the markings. A ray meets the ground analytically (the marking under the hit is
// looked up in its cell, only when no solid is nearer); it walks the solid cells it crosses
// (Amanatides-Woo) below the tallest solid's top and stops at the first cell whose far edge is
// beyond its nearest hit. The Scene must outlive the caster and not change.
class GridCaster final : public RayCaster {
 public:
  explicit GridCaster(const Scene& scene, double cell_m = 4.0, double marking_cell_m = 2.0);
  std::optional<Hit> cast(Vec3 origin, Vec3 direction, double max_range_m) const override;

  // An axis-aligned footprint on the ground plane.
  struct Rect {
    double x0, y0, x1, y1;
  };
  // Index lists per cell, flat: cell c holds items[start[c]] .. items[start[c + 1] - 1], in
  // increasing order.
  struct CellIndex {
    double x0 = 0, y0 = 0, cell_m = 1;
    int nx = 0, ny = 0;
    std::vector<std::uint32_t> start, items;
    void build(const std::vector<Rect>& rects, double cell_m);
    bool empty() const { return items.empty(); }
  };

 private:
  Material ground_material(Vec2 p) const;
  // Calls test(solid) for the solids of each cell the ray crosses within [0, max_t], nearest
  // cell first, until a cell ends beyond limit() (the nearest hit so far).
  template <typename Test, typename Limit>
  void walk_solids(Vec3 o, Vec3 d, double max_t, Test&& test, Limit&& limit) const;

  const Scene& scene_;
  CellIndex solids_;    // boxes as i, cylinders as boxes.size() + i, boards after those
  CellIndex markings_;  // scene.markings indices
  double top_z_ = 0;    // the highest point of any solid
};

// The ground (with its markings) and each solid kind, shared by both casters.
namespace intersect {
// The ground plane z = 0 alone: the distance along the ray, if within max_t.
std::optional<double> ground_distance(Vec3 o, Vec3 d, double max_t);
Vec2 ground_point(Vec3 o, Vec3 d, double t);
// The material of the ground at p: the first marking containing it, else the scene's ground.
Material ground_material(const Scene& scene, Vec2 p);
bool inside(const Marking& marking, Vec2 p);
std::optional<Hit> ground(const Scene& scene, Vec3 o, Vec3 d, double max_t);
std::optional<Hit> box(const Box& box, Vec3 o, Vec3 d, double max_t);
std::optional<Hit> cylinder(const Cylinder& c, Vec3 o, Vec3 d, double max_t);
std::optional<Hit> board(const Checkerboard& b, Vec3 o, Vec3 d, double max_t);
}  // namespace intersect

}  // namespace zeus::sim_world
