// Nonlinear MPC on the kinematic bicycle. Over N steps of dt it minimises
//   sum_k=1..N  w_k [ wlon e_lon^2 + wlat e_lat^2 + wh (theta - theta_ref)^2 + wv (v - v_ref)^2 ]
//   + sum_k=0..N-1  [ ra (a_k - a_k-1)^2 + rd (delta_k - delta_k-1)^2 ]
// (e_lon, e_lat: the position error in the reference pose's frame; w_k = 1, w_N = terminal;
// u_-1 = the input applied last), subject to the model, a_min <= a <= a_max,
// |delta| <= delta_max, |a_k - a_k-1| <= jerk_max dt, |delta_k - delta_k-1| <= steer_rate dt,
// v_min <= v_k <= v_max and |v_k^2 tan(delta_k) / L| <= lat_accel_max.
// By sequential quadratic programming: each iteration rolls the inputs out, linearises the
// model (exactly, with dual numbers) and the lateral-acceleration constraint about that
// trajectory, condenses the states away into a dense QP in the 2N input changes, solves it
// (dense_qp.hpp) and takes a step that lowers an l1 merit function. Gauss-Newton: the cost is
// a sum of squares, so its Hessian is used without the model's second derivatives. A solve
// starts from the previous solution shifted by the time elapsed (the warm start).
#pragma once

#include <optional>
#include <vector>

#include "zeus/reference/control/bicycle.hpp"
#include "zeus/reference/control/dense_qp.hpp"

namespace zeus::reference {

struct NmpcLimits {
  double speed_min = 0, speed_max = 20;      // m/s
  double accel_min = -3.0, accel_max = 2.0;  // m/s^2
  double jerk_max = 3.0;                     // m/s^3
  double steer_max = 0.5;                    // rad
  double steer_rate_max = 0.5;               // rad/s
  double lat_accel_max = 3.0;                // m/s^2
};

struct NmpcWeights {
  double longitudinal = 2, lateral = 20, heading = 10, speed = 2;
  double accel_change = 5, steer_change = 200;
  double terminal = 3;  // factor on the last stage's tracking terms
};

struct NmpcConfig {
  int horizon = 20;  // N
  double dt = 0.1;   // s
  double wheelbase_m = 2.7;
  NmpcLimits limits;
  NmpcWeights weights;
  int max_sqp_iterations = 3;
  double sqp_tolerance = 1e-6;  // on the input step's max norm
  QpSettings qp;
};

struct NmpcProblem {
  double time = 0;  // of x0, s (any epoch): the warm start is shifted by the time elapsed
  VehicleState x0;
  ControlInput previous;                // the input applied last (u_-1)
  std::vector<VehicleState> reference;  // N states at time + dt, ..., time + N dt
};

enum class NmpcStatus { kSolved, kIterationLimit, kQpFailed, kBadInput };
const char* to_string(NmpcStatus status);

struct NmpcSolution {
  NmpcStatus status = NmpcStatus::kBadInput;
  std::vector<ControlInput> inputs;     // N
  std::vector<VehicleState> predicted;  // N + 1, predicted[0] = x0
  double objective = 0;
  int sqp_iterations = 0;
  int qp_iterations = 0;     // summed over the SQP iterations
  double max_violation = 0;  // of the constraints, at the returned inputs
};

class Nmpc {
 public:
  explicit Nmpc(NmpcConfig config);

  // With the previous solution (shifted) as initial guess, or `initial` when given (N inputs).
  NmpcSolution solve(const NmpcProblem& problem,
                     const std::optional<std::vector<ControlInput>>& initial = std::nullopt);
  // Forget the warm start (after a stop, a disengage, a jump in the state).
  void reset() { warm_.reset(); }
  const NmpcConfig& config() const { return config_; }

 private:
  NmpcConfig config_;
  struct Warm {
    double time;
    std::vector<ControlInput> inputs;
  };
  std::optional<Warm> warm_;
};

// The objective above and the largest constraint violation of `inputs` rolled out from x0.
double nmpc_objective(const NmpcConfig& config, const NmpcProblem& problem,
                      const std::vector<ControlInput>& inputs);
double nmpc_violation(const NmpcConfig& config, const NmpcProblem& problem,
                      const std::vector<ControlInput>& inputs);
std::vector<VehicleState> rollout(const NmpcConfig& config, const VehicleState& x0,
                                  const std::vector<ControlInput>& inputs);

}  // namespace zeus::reference
