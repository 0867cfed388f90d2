#include "bench.hpp"

namespace zeus::zeusctl::test {

SimBench::SimBench(const std::string& test_name, itest::BenchOptions options)
    : itest::Bench(test_name, std::move(options)) {
  reaper_ = std::make_unique<Reaper>("kill -INT " + std::to_string(zeusd().pid()) +
                                     "; sleep 3; kill -TERM " + std::to_string(sim().pid()));
}

}  // namespace zeus::zeusctl::test
