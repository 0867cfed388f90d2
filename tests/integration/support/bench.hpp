// One bench per test: a fresh vbus and DDS domain, zeus-vehicle-sim (with its control socket
// and ground-truth state), zeusd with a generated config, and a probe recording the bus.
// When the bench ends, the independent envelope checker (tests/envelope) reads zeusd's own
// recording (dir()/bus.log, its frames marked T) and every violation fails the test.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bus_probe.hpp"
#include "child_process.hpp"
#include "sim_control.hpp"
#include "zeus/safety/types.hpp"
#include "zeus/testing/dds_domain.hpp"
#include "zeus/vehicle_adapter/profile.hpp"

namespace zeus::itest {

struct BenchOptions {
  std::string extra_yaml;  // appended to the generated zeusd.yaml
  bool start_zeusd = true;
  std::vector<std::string> zeusd_args;
  std::vector<std::string> sim_args;
  std::vector<nlohmann::json> sim_requests;  // sent to the simulator before zeusd starts
  bool wait_for_feedback = true;  // false: zeusd may still be waiting for some report message
  // Only for a test that makes zeusd put frames outside the envelope on the bus on purpose:
  // say why in the test.
  bool check_envelope = true;
  // The vehicle profile zeusd and the simulator run (empty: daemon/profiles/zeus_dbw.yaml),
  // and a DBC overriding the profile's (empty: the profile's own).
  std::filesystem::path profile;
  std::filesystem::path dbc;
};

class Bench {
 public:
  Bench(const std::string& test_name, BenchOptions options = {});
  ~Bench();

  // Empty when everything needed is built; else what is missing (the test skips).
  static std::string missing_binaries();

  const std::filesystem::path& dir() const { return dir_; }
  const std::string& bus_uri() const { return bus_uri_; }
  std::uint32_t domain() const { return domain_; }
  std::string domain_env() const { return "ZEUS_DDS_DOMAIN=" + std::to_string(domain_); }
  const std::filesystem::path& config_path() const { return config_; }
  const vehicle_adapter::SafetyProfile& profile() const { return profile_; }

  ChildProcess& zeusd() { return *zeusd_; }
  ChildProcess& sim() { return *sim_; }
  SimControl& control() { return *control_; }
  BusProbe& probe() { return *probe_; }

  // Waits for zeusd to log a transition into `mode`.
  bool wait_for_mode(safety::Mode mode, std::chrono::milliseconds timeout);
  // Waits until the simulator's ground truth satisfies pred.
  bool wait_for_sim(const std::function<bool(const nlohmann::json&)>& pred,
                    std::chrono::milliseconds timeout);
  // Starts the commanding client process; its command log is dir()/<name>.cmdlog.
  std::unique_ptr<ChildProcess> start_commander(const std::string& name,
                                                std::vector<std::string> args = {});
  std::filesystem::path command_log(const std::string& name) const {
    return dir_ / (name + ".cmdlog");
  }
  // zeusd's recording of the bus (--record): every frame it received (R) and sent (T).
  std::filesystem::path recording() const { return dir_ / "bus.log"; }
  // Stops zeusd (SIGINT, as the destructor does) and runs the envelope checker over its
  // recording now; the destructor then has nothing left to check.
  void stop_zeusd_and_check_envelope();

 private:
  std::filesystem::path dir_;
  std::string bus_uri_;
  zeus::testing::DdsDomainLease domain_lease_;  // exclusive among parallel tests
  std::uint32_t domain_;
  std::filesystem::path config_;
  std::filesystem::path profile_path_;
  std::filesystem::path dbc_path_;  // the DBC given instead of the profile's ("" = its own)
  vehicle_adapter::SafetyProfile profile_;
  bool check_envelope_ = true;
  std::unique_ptr<ChildProcess> sim_;
  std::unique_ptr<SimControl> control_;
  std::unique_ptr<BusProbe> probe_;
  std::unique_ptr<ChildProcess> zeusd_;
};

// Last "sent" line of a commander log: wall-clock stamp and the accel it commanded.
struct SentCommand {
  std::uint64_t sequence = 0;
  std::int64_t wall_ns = 0;
  double steer_rad = 0.0;
  double accel_mps2 = 0.0;
};
// In a TEST body: skips it (GTEST_SKIP) naming what is not built; `missing` is a string
// expression, empty when every binary the test runs is there (e.g. Bench::missing_binaries()).
#define ZEUS_SKIP_UNLESS_BUILT(missing)                                      \
  do {                                                                       \
    if (const std::string zeus_missing = (missing); !zeus_missing.empty()) { \
      GTEST_SKIP() << "not built yet: " << zeus_missing;                     \
    }                                                                        \
  } while (false)

std::optional<SentCommand> last_sent(const std::filesystem::path& command_log);
// The logged command with this sequence number (the client logs each one before sending it).
std::optional<SentCommand> sent_with_sequence(const std::filesystem::path& command_log,
                                              std::uint64_t sequence);
// The sequence of the newest command zeusd held when it entered `mode` (its transition log line).
std::optional<std::uint64_t> last_command_before(const std::string& zeusd_log, safety::Mode mode);
std::string read_file(const std::filesystem::path& path);
// The envelope checker over a zeusd recording: every violation as one line (the checker's
// file:line: rule: value (bound): detail | frame); a line naming the problem if the recording
// or the profile cannot be read. `dbc`: the DBC given instead of the profile's ("" = its own).
std::vector<std::string> envelope_violations(const std::filesystem::path& recording,
                                             const std::filesystem::path& profile_yaml,
                                             const std::filesystem::path& dbc = {});

}  // namespace zeus::itest
