// The SQP controller against Ipopt on the same optimal-control problems: the same objective
// and the same inputs, within tolerance, and no constraint violated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ipopt_nmpc.hpp"
#include "nmpc_problems.hpp"

namespace zeus::reference::testing {
namespace {

NmpcConfig converged_config() {
  NmpcConfig c;
  c.max_sqp_iterations = 100;
  c.sqp_tolerance = 1e-9;
  return c;
}

class NmpcAgainstIpopt : public ::testing::TestWithParam<int> {};

TEST_P(NmpcAgainstIpopt, SameObjectiveAndInputs) {
  const NmpcConfig config = converged_config();
  const NamedProblem named = nmpc_problems(config)[static_cast<std::size_t>(GetParam())];
  SCOPED_TRACE(named.name);
  const IpoptNmpcResult ipopt = solve_with_ipopt(config, named.problem);
  ASSERT_TRUE(ipopt.solved) << ipopt.status;

  Nmpc nmpc(config);
  const NmpcSolution ours = nmpc.solve(named.problem);
  ASSERT_EQ(ours.status, NmpcStatus::kSolved) << to_string(ours.status);
  EXPECT_LT(ours.max_violation, 1e-6);

  // Ipopt's inputs judged by our objective (its states are consistent with its inputs).
  const double ipopt_objective = nmpc_objective(config, named.problem, ipopt.inputs);
  EXPECT_NEAR(ipopt_objective, ipopt.objective, 1e-6 * (1 + ipopt.objective));
  EXPECT_NEAR(ours.objective, ipopt.objective, 1e-5 * (1 + ipopt.objective));
  double worst = 0;
  for (std::size_t k = 0; k < ours.inputs.size(); ++k) {
    worst = std::max(worst, std::abs(ours.inputs[k].accel - ipopt.inputs[k].accel));
    worst = std::max(worst, std::abs(ours.inputs[k].steer - ipopt.inputs[k].steer));
  }
  EXPECT_LT(worst, 1e-3) << "largest input difference";
  RecordProperty("sqp_iterations", ours.sqp_iterations);
  RecordProperty("ipopt_iterations", ipopt.iterations);
}

INSTANTIATE_TEST_SUITE_P(
    Problems, NmpcAgainstIpopt, ::testing::Range(0, 5),
    [](const ::testing::TestParamInfo<int>& param_info) {
      return nmpc_problems(NmpcConfig{})[static_cast<std::size_t>(param_info.param)].name;
    });

// The problems are built so that their constraints bind: otherwise agreement would prove less.
TEST(NmpcAgainstIpoptProblems, ConstraintsBindWhereIntended) {
  const NmpcConfig config = converged_config();
  const auto problems = nmpc_problems(config);
  Nmpc nmpc(config);
  const NmpcSolution accel = nmpc.solve(problems[1].problem);
  double max_accel = 0;
  for (const ControlInput& u : accel.inputs) max_accel = std::max(max_accel, u.accel);
  EXPECT_NEAR(max_accel, config.limits.accel_max, 1e-6);
  nmpc.reset();
  const NmpcSolution curve = nmpc.solve(problems[2].problem);
  double max_lat = 0;
  for (std::size_t k = 0; k < curve.inputs.size(); ++k) {
    const double v = curve.predicted[k].speed;
    max_lat = std::max(max_lat, v * v * std::tan(curve.inputs[k].steer) / config.wheelbase_m);
  }
  EXPECT_NEAR(max_lat, config.limits.lat_accel_max, 1e-5);
  nmpc.reset();
  const NmpcSolution stop = nmpc.solve(problems[3].problem);
  EXPECT_NEAR(stop.predicted.back().speed, 0, 1e-6);
}

}  // namespace
}  // namespace zeus::reference::testing
