#include "bench.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <thread>

namespace zeus::zeusctl::test {

SimBench::SimBench(const std::string& test_name) : dir_(itest::test_dir(test_name)) {
  const std::string bus = "vbus:" + itest::unique_bus_name(test_name);
  sim_ = std::make_unique<itest::ChildProcess>(
      std::vector<std::string>{itest::binary("zeus-vehicle-sim").string(), "--bus", bus,
                               "--control", (dir_ / "sim.sock").string()},
      dir_ / "sim.log");
  // Ahead of builds sharing the machine, as in tests/integration.
  sim_->set_nice(-10);
  control_ = std::make_unique<itest::SimControl>(dir_ / "sim.sock", std::chrono::seconds(10));
  const auto config = dir_ / "zeusd.yaml";
  std::ofstream(config) << "vehicle:\n  profile: " << ZEUS_SOURCE_DIR
                        << "/daemon/profiles/zeus_dbw.yaml\n"
                        << "can:\n  bus: \"" << bus << "\"\n"
                        << "link:\n  domain_id: " << domain_.id() << "\n"
                        << "control:\n  status_period_s: 0.5\n  shutdown_timeout_s: 15\n";
  zeusd_ = std::make_unique<itest::ChildProcess>(
      std::vector<std::string>{itest::binary("zeusd").string(), "--config", config.string()},
      dir_ / "zeusd.log");
  zeusd_->set_nice(-10);
  reaper_ = std::make_unique<Reaper>("kill -INT " + std::to_string(zeusd_->pid()) +
                                     "; sleep 3; kill -TERM " + std::to_string(sim_->pid()));
  if (!zeusd_->wait_for_log("started profile=", std::chrono::seconds(10))) {
    throw std::runtime_error("zeusd did not start:\n" + zeusd_->log());
  }
}

SimBench::~SimBench() {
  if (zeusd_) {
    zeusd_->signal(SIGINT);
    zeusd_->wait(std::chrono::seconds(20));
  }
  control_.reset();
  if (sim_) {
    sim_->signal(SIGTERM);
    sim_->wait(std::chrono::seconds(5));
  }
}

bool SimBench::wait_for_mode(const std::string& mode, std::chrono::milliseconds timeout) {
  return zeusd_->wait_for_log(" to=" + mode + " ", timeout);
}

bool SimBench::wait_for_sim(const std::function<bool(const nlohmann::json&)>& pred,
                            std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (pred(control_->state())) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred(control_->state());
}

}  // namespace zeus::zeusctl::test
