#include "zeus/sim_lidar/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zeus::sim_lidar {

Scene Scene::default_scene(double sensor_height_m) {
  Scene scene;
  scene.ground_z_m = -sensor_height_m;
  const double g = scene.ground_z_m;
  scene.boxes = {
      {{8.0, -1.0, g}, {12.5, 1.0, g + 1.5}, 150},    // a car ahead
      {{-20.0, 6.0, g}, {25.0, 6.5, g + 3.0}, 90},    // a wall on the left
      {{-6.0, -4.5, g}, {-5.6, -4.1, g + 4.0}, 200},  // a post behind right
      {{3.0, -9.0, g}, {6.0, -7.0, g + 2.2}, 110},    // a van on the right
  };
  return scene;
}

std::optional<Hit> Scene::cast(const Point3& o, const Point3& d) const {
  double best = std::numeric_limits<double>::infinity();
  std::uint8_t intensity = 0;
  if (d.z < -1e-9) {
    const double t = (ground_z_m - o.z) / d.z;
    if (t > 0) {
      best = t;
      intensity = ground_intensity;
    }
  }
  const double origin[3] = {o.x, o.y, o.z}, dir[3] = {d.x, d.y, d.z};
  for (const Box& box : boxes) {
    const double lo[3] = {box.min.x, box.min.y, box.min.z},
                 hi[3] = {box.max.x, box.max.y, box.max.z};
    double t_near = 0.0, t_far = best;
    bool miss = false;
    for (int axis = 0; axis < 3 && !miss; ++axis) {
      if (std::fabs(dir[axis]) < 1e-12) {
        miss = origin[axis] < lo[axis] || origin[axis] > hi[axis];
        continue;
      }
      double t0 = (lo[axis] - origin[axis]) / dir[axis], t1 = (hi[axis] - origin[axis]) / dir[axis];
      if (t0 > t1) std::swap(t0, t1);
      t_near = std::max(t_near, t0);
      t_far = std::min(t_far, t1);
      miss = t_near > t_far;
    }
    if (!miss && t_near > 0 && t_near < best) {
      best = t_near;
      intensity = box.intensity;
    }
  }
  if (!std::isfinite(best)) return std::nullopt;
  return Hit{best, intensity};
}

}  // namespace zeus::sim_lidar
