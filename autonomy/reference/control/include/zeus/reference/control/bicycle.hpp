// The kinematic bicycle about the rear axle: state (x, y, heading, speed), input (acceleration,
// front-wheel angle). Templated on the scalar so the same model is evaluated in doubles and
// differentiated exactly with dual numbers (the controller's linearisation, the tests' NLP).
#pragma once

#include <array>
#include <cmath>

namespace zeus::reference {

struct VehicleState {
  double x = 0, y = 0;
  double heading = 0;  // rad
  double speed = 0;    // m/s
};

struct ControlInput {
  double accel = 0;  // m/s^2
  double steer = 0;  // front-wheel angle, rad, positive left
};

template <class T>
std::array<T, 4> bicycle_derivative(const std::array<T, 4>& x, const std::array<T, 2>& u,
                                    double wheelbase_m) {
  using std::cos;
  using std::sin;
  using std::tan;
  return {x[3] * cos(x[2]), x[3] * sin(x[2]), x[3] * tan(u[1]) / wheelbase_m, u[0]};
}

// One step of dt with the input held (zero-order hold), by classical Runge-Kutta 4.
template <class T>
std::array<T, 4> bicycle_step(const std::array<T, 4>& x, const std::array<T, 2>& u,
                              double wheelbase_m, double dt) {
  auto add = [](const std::array<T, 4>& a, const std::array<T, 4>& b, double f) {
    return std::array<T, 4>{a[0] + f * b[0], a[1] + f * b[1], a[2] + f * b[2], a[3] + f * b[3]};
  };
  const auto k1 = bicycle_derivative(x, u, wheelbase_m);
  const auto k2 = bicycle_derivative(add(x, k1, dt / 2), u, wheelbase_m);
  const auto k3 = bicycle_derivative(add(x, k2, dt / 2), u, wheelbase_m);
  const auto k4 = bicycle_derivative(add(x, k3, dt), u, wheelbase_m);
  std::array<T, 4> next;
  for (int i = 0; i < 4; ++i)
    next[i] = x[i] + (dt / 6) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return next;
}

inline std::array<double, 4> as_array(const VehicleState& s) {
  return {s.x, s.y, s.heading, s.speed};
}
inline VehicleState as_state(const std::array<double, 4>& a) {
  return {a[0], a[1], a[2], a[3]};
}

}  // namespace zeus::reference
