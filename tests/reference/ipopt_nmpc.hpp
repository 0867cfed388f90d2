// The controller's optimal-control problem written independently as a multiple-shooting NLP
// (inputs and states both variables, the model as equality constraints, every inequality
// explicit) and solved by Ipopt: the reference the SQP solver is checked and benchmarked
// against. Only the model (bicycle.hpp) is shared with the code under test.
#pragma once

#include <string>
#include <vector>

#include "zeus/reference/control/nmpc.hpp"

namespace zeus::reference::testing {

struct IpoptNmpcResult {
  bool solved = false;
  std::string status;
  std::vector<ControlInput> inputs;
  std::vector<VehicleState> states;  // x_1..x_N as Ipopt left them
  double objective = 0;
  int iterations = 0;
};

// Starts from zero inputs and their rollout; tolerance on Ipopt's scaled KKT error.
IpoptNmpcResult solve_with_ipopt(const NmpcConfig& config, const NmpcProblem& problem,
                                 double tolerance = 1e-8);

}  // namespace zeus::reference::testing
