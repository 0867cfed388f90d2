// A bench for one zeusctl test: tests/integration's Bench (zeus-vehicle-sim with its control
// socket and ground truth, zeusd on a fresh vbus and a DDS domain reserved for this test), plus
// a reaper that stops zeusd and the simulator even if ctest kills the test process (tmux panes
// would otherwise keep commanding a car nobody watches).
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "support.hpp"
#include "support/bench.hpp"

namespace zeus::zeusctl::test {

class SimBench : public itest::Bench {
 public:
  explicit SimBench(const std::string& test_name, itest::BenchOptions options = {});

  nlohmann::json sim_state() { return control().state(); }

 private:
  std::unique_ptr<Reaper> reaper_;
};

}  // namespace zeus::zeusctl::test
