// A bench for one test: zeus-vehicle-sim (control socket, ground truth) and zeusd on a fresh
// vbus and on a DDS domain reserved for this test (zeus::testing::DdsDomainLease, shared by
// every test folder): two zeusds on one domain would both answer every client.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "support.hpp"
#include "support/child_process.hpp"
#include "support/sim_control.hpp"
#include "zeus/testing/dds_domain.hpp"

namespace zeus::zeusctl::test {

using DomainLease = zeus::testing::DdsDomainLease;

class SimBench {
 public:
  explicit SimBench(const std::string& test_name);
  ~SimBench();  // zeusd first (it safe-stops against the running simulator), then the sim

  const std::filesystem::path& dir() const { return dir_; }
  std::string domain_env() const { return "ZEUS_DDS_DOMAIN=" + std::to_string(domain_.id()); }
  itest::ChildProcess& zeusd() { return *zeusd_; }
  itest::SimControl& control() { return *control_; }
  nlohmann::json sim_state() { return control_->state(); }

  // Waits for zeusd to log a transition into `mode` ("ENGAGED", "SAFE_STOP", ...).
  bool wait_for_mode(const std::string& mode, std::chrono::milliseconds timeout);
  bool wait_for_sim(const std::function<bool(const nlohmann::json&)>& pred,
                    std::chrono::milliseconds timeout);

 private:
  DomainLease domain_;
  std::filesystem::path dir_;
  std::unique_ptr<itest::ChildProcess> sim_;
  std::unique_ptr<itest::SimControl> control_;
  std::unique_ptr<itest::ChildProcess> zeusd_;
  std::unique_ptr<Reaper> reaper_;  // stops zeusd and the simulator if this process is killed
};

}  // namespace zeus::zeusctl::test
