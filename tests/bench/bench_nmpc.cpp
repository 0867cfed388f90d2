// One controller solve at N = 20 on each test problem: the SQP/interior-point controller from a
// cold start, warm-started as in closed loop (the previous solution shifted one step), and
// Ipopt solving the same problem written as a multiple-shooting NLP.
#include <benchmark/benchmark.h>

#include "ipopt_nmpc.hpp"
#include "nmpc_problems.hpp"

namespace zeus::reference::testing {
namespace {

void BM_NmpcCold(benchmark::State& state) {
  const NmpcConfig config;
  const NmpcProblem problem =
      nmpc_problems(config)[static_cast<std::size_t>(state.range(0))].problem;
  Nmpc nmpc(config);
  for (auto _ : state) {
    nmpc.reset();
    benchmark::DoNotOptimize(nmpc.solve(problem));
  }
}

void BM_NmpcWarm(benchmark::State& state) {
  const NmpcConfig config;
  NmpcProblem problem = nmpc_problems(config)[static_cast<std::size_t>(state.range(0))].problem;
  Nmpc nmpc(config);
  nmpc.solve(problem);
  for (auto _ : state) {
    // Same problem one step later in time: the warm start is shifted by one input.
    problem.time += config.dt;
    benchmark::DoNotOptimize(nmpc.solve(problem));
  }
}

void BM_Ipopt(benchmark::State& state) {
  const NmpcConfig config;
  const NmpcProblem problem =
      nmpc_problems(config)[static_cast<std::size_t>(state.range(0))].problem;
  for (auto _ : state) benchmark::DoNotOptimize(solve_with_ipopt(config, problem, 1e-8));
}

BENCHMARK(BM_NmpcCold)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NmpcWarm)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Ipopt)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace zeus::reference::testing

BENCHMARK_MAIN();
