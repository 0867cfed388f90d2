// A synthetic world for the simulated LIDAR: a ground plane and axis-aligned boxes, in the
// sensor frame (x forward, y left, z up, metres). Ray casting is exact (slab test).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "zeus/lidar/decoder.hpp"

namespace zeus::sim_lidar {

using lidar::Point3;

struct Box {
  Point3 min, max;
  std::uint8_t intensity = 120;
};

struct Hit {
  double distance_m = 0;  // along the unit direction
  std::uint8_t intensity = 0;
};

struct Scene {
  double ground_z_m = -1.8;  // sensor height above the road
  std::uint8_t ground_intensity = 40;
  std::vector<Box> boxes;

  // Ground plus a car-sized box ahead, a wall on the left, a post behind right.
  static Scene default_scene(double sensor_height_m = 1.8);
  // Nearest surface along origin + t * direction (direction unit length), t > 0.
  std::optional<Hit> cast(const Point3& origin, const Point3& direction) const;
};

}  // namespace zeus::sim_lidar
