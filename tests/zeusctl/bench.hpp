// A bench for one test: zeus-vehicle-sim (control socket, ground truth) and zeusd on a fresh
// vbus and on a DDS domain reserved for this test. The domains come from 220..229, which the
// other test folders' pid-based choices (10..219) never use, and a lock file per domain
// keeps two zeusctl tests running at once apart: two zeusds on one domain would both answer
// every client.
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

namespace zeus::zeusctl::test {

class DomainLease {
 public:
  DomainLease();  // waits (up to 60 s) for a free domain; throws when none frees up
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  std::uint32_t id() const { return id_; }

 private:
  int fd_ = -1;
  std::uint32_t id_ = 0;
};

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
