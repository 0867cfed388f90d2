#include "bench.hpp"

namespace zeus::zeusctl::test {

SimBench::SimBench(const std::string& test_name) : itest::Bench(test_name) {
  reaper_ = std::make_unique<Reaper>("kill -INT " + std::to_string(zeusd().pid()) +
                                     "; sleep 3; kill -TERM " + std::to_string(sim().pid()));
}

}  // namespace zeus::zeusctl::test
