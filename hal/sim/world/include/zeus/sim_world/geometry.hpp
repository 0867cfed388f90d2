// Small value types of the world: vectors and rigid poses in a local ENU frame (x east,
// y north, z up, metres; yaw counter-clockwise from east). Vehicle and sensor frames follow
// the same right-handed convention (x forward, y left, z up) unless a sensor says otherwise.
#pragma once

#include <array>
#include <cmath>

namespace zeus::sim_world {

struct Vec2 {
  double x = 0, y = 0;
};
struct Vec3 {
  double x = 0, y = 0, z = 0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) {
  return {a.x + b.x, a.y + b.y};
}
inline Vec2 operator-(Vec2 a, Vec2 b) {
  return {a.x - b.x, a.y - b.y};
}
inline Vec2 operator*(Vec2 a, double s) {
  return {a.x * s, a.y * s};
}
inline double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
inline double norm(Vec2 a) {
  return std::hypot(a.x, a.y);
}

inline Vec3 operator+(Vec3 a, Vec3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Vec3 operator-(Vec3 a, Vec3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Vec3 operator*(Vec3 a, double s) {
  return {a.x * s, a.y * s, a.z * s};
}
inline double dot(Vec3 a, Vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(Vec3 a) {
  return std::sqrt(dot(a, a));
}

// A rigid transform T_a_b: maps a point given in frame b into frame a (p_a = R p_b + t).
struct Pose {
  std::array<std::array<double, 3>, 3> r{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  Vec3 t{};

  static Pose from_xyz_rpy(Vec3 t, double roll, double pitch, double yaw);
  static Pose planar(double x, double y, double yaw) { return from_xyz_rpy({x, y, 0}, 0, 0, yaw); }

  Vec3 rotate(Vec3 v) const {
    return {r[0][0] * v.x + r[0][1] * v.y + r[0][2] * v.z,
            r[1][0] * v.x + r[1][1] * v.y + r[1][2] * v.z,
            r[2][0] * v.x + r[2][1] * v.y + r[2][2] * v.z};
  }
  Vec3 apply(Vec3 p) const { return rotate(p) + t; }
  Pose inverse() const;
  // (*this) * other: first other, then this (T_a_c = T_a_b * T_b_c).
  Pose operator*(const Pose& other) const;
  double yaw() const { return std::atan2(r[1][0], r[0][0]); }
};

}  // namespace zeus::sim_world
