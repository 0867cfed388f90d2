#include "zeus/sim_world/geometry.hpp"

namespace zeus::sim_world {

Pose Pose::from_xyz_rpy(Vec3 t, double roll, double pitch, double yaw) {
  // R = Rz(yaw) * Ry(pitch) * Rx(roll), the usual aerospace/ROS order.
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Pose p;
  p.r = {{{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
          {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
          {-sp, cp * sr, cp * cr}}};
  p.t = t;
  return p;
}

Pose Pose::inverse() const {
  Pose inv;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) inv.r[i][j] = r[j][i];
  const Vec3 rt = inv.rotate(t);
  inv.t = {-rt.x, -rt.y, -rt.z};
  return inv;
}

Pose Pose::operator*(const Pose& o) const {
  Pose out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += r[i][k] * o.r[k][j];
      out.r[i][j] = s;
    }
  out.t = apply(o.t);
  return out;
}

}  // namespace zeus::sim_world
