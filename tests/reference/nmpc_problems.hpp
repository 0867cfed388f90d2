// Controller problems shared by the tests and the benchmark: each exercises a different set of
// active constraints.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "zeus/reference/control/nmpc.hpp"

namespace zeus::reference::testing {

struct NamedProblem {
  std::string name;
  NmpcProblem problem;
};

// Reference along a circle of radius r (left turn) from the origin heading +x at speed v.
inline std::vector<VehicleState> circle_reference(const NmpcConfig& c, double r, double v) {
  std::vector<VehicleState> ref;
  for (int k = 1; k <= c.horizon; ++k) {
    const double s = v * k * c.dt, a = s / r;
    ref.push_back({r * std::sin(a), r * (1 - std::cos(a)), a, v});
  }
  return ref;
}

// Reference along +x: speed v0 changing at `accel` (stopping at 0), from x = 0.
inline std::vector<VehicleState> line_reference(const NmpcConfig& c, double v0, double accel) {
  std::vector<VehicleState> ref;
  double s = 0, v = v0;
  for (int k = 1; k <= c.horizon; ++k) {
    const double v_next = std::max(0.0, v + accel * c.dt);
    s += 0.5 * (v + v_next) * c.dt;
    v = v_next;
    ref.push_back({s, 0, 0, v});
  }
  return ref;
}

inline std::vector<NamedProblem> nmpc_problems(const NmpcConfig& c) {
  std::vector<NamedProblem> out;
  // Offset and misaligned on a straight road: steering only, nothing binds.
  out.push_back({"lateral_offset", {0, {0, 0.5, 0.1, 5}, {0, 0}, line_reference(c, 5, 0)}});
  // Asked to speed up much faster than allowed: acceleration and jerk bind.
  out.push_back({"hard_acceleration", {0, {0, 0, 0, 2}, {0, 0}, line_reference(c, 2, 6)}});
  // A tight turn too fast for the lateral-acceleration limit.
  out.push_back({"fast_curve", {0, {0, 0, 0, 9}, {0, 0}, circle_reference(c, 20, 9)}});
  // Braking to a stop, then standing: the speed floor and jerk bind.
  out.push_back({"stop", {0, {0, 0, 0, 4}, {-1.0, 0}, line_reference(c, 4, -3)}});
  // Entering a curve with a heading error from a previous steering angle.
  out.push_back({"curve_entry", {0, {0, -0.3, -0.05, 6}, {0.3, 0.05}, circle_reference(c, 30, 6)}});
  return out;
}

}  // namespace zeus::reference::testing
