// One bench per test: a fresh vbus (or the bus ZEUS_ITEST_CAN_BUS names) and DDS domain,
// zeus-vehicle-sim (with its control socket and ground-truth state), zeusd with a generated config,
// and a probe recording the bus. When the bench ends, the independent envelope checker
// (tests/envelope) reads zeusd's own recording (dir()/bus.log, its frames marked T) and every
// violation fails the test.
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
  // zeusd's DDS Security identity directory (empty: unsecured, as the bench on loopback runs).
  std::filesystem::path identity;
  // Where the kernel permits SCHED_FIFO: zeusd with control.realtime_priority
  // (kZeusdRealtimePriority), the simulated ECU and the commanding client under chrt -f
  // (kPeerRealtimePriority), as a car's ECU keeps its cycle whatever the host does. A timing
  // cell then measures zeusd, not the test machine's load. Without the permission they run at
  // nice -10 and realtime_note() says so.
  bool realtime = true;
  // Where zeusd records (--record); empty: dir()/bus.log.
  std::filesystem::path recording_path;
};

constexpr int kZeusdRealtimePriority = 20;
constexpr int kPeerRealtimePriority = 10;

// Whether this process may run threads at SCHED_FIFO and lock memory (probed once).
bool realtime_permitted();
// Empty when realtime_permitted(); else the sentence a test prints about running without it.
std::string realtime_note();
// The argv prefix that starts a process at `fifo_priority` (chrt -f) where permitted, at
// nice -10 otherwise (nice(1)/chrt(1) set it before exec, so every thread inherits it).
std::vector<std::string> priority_prefix(int fifo_priority = kPeerRealtimePriority);

// The calling thread of the test itself at SCHED_FIFO kPeerRealtimePriority while it lives,
// where permitted (its old policy back at the end): for a test thread that must act within a
// frame cycle of something it saw on the bus.
class RealtimeThreadScope {
 public:
  RealtimeThreadScope();
  ~RealtimeThreadScope();
  RealtimeThreadScope(const RealtimeThreadScope&) = delete;
  RealtimeThreadScope& operator=(const RealtimeThreadScope&) = delete;

 private:
  bool changed_ = false;
  int policy_ = 0;
  int priority_ = 0;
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
  // Starts zeusd again on the same config after it died (its recording: dir()/bus.<n>.log,
  // log zeusd.<n>.log) and waits for it to start; zeusd() is the new one.
  void restart_zeusd(bool wait_for_feedback = true);
  std::filesystem::path command_log(const std::string& name) const {
    return dir_ / (name + ".cmdlog");
  }
  // zeusd's recording of the bus (--record): every frame it received (R) and sent (T).
  std::filesystem::path recording() const {
    if (!recording_path_.empty()) return recording_path_;
    return zeusd_starts_ <= 1 ? dir_ / "bus.log"
                              : dir_ / ("bus." + std::to_string(zeusd_starts_) + ".log");
  }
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
  bool realtime_ = true;
  std::filesystem::path recording_path_;
  std::vector<std::string> zeusd_args_;
  int zeusd_starts_ = 0;
  std::unique_ptr<ChildProcess> sim_;
  std::unique_ptr<SimControl> control_;
  std::unique_ptr<BusProbe> probe_;
  std::unique_ptr<ChildProcess> zeusd_;
  void start_zeusd(bool wait_for_feedback);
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
// The safe stop after zeusd lost its commander (killed, frozen, cut off, too slow): the first
// safe-stop frame on the bus within `deadline_ms` of the newest command zeusd held (found by
// sequence in the client's log `name`), later than the watchdog could fire, then standstill,
// Park and STANDBY. gtest assertions; call after the commander was lost.
void expect_safe_stop_after_losing_the_commander(Bench& bench, const std::string& name,
                                                 double deadline_ms = 110.0);
// The envelope checker over a zeusd recording: every violation as one line (the checker's
// file:line: rule: value (bound): detail | frame); a line naming the problem if the recording
// or the profile cannot be read. `dbc`: the DBC given instead of the profile's ("" = its own).
std::vector<std::string> envelope_violations(const std::filesystem::path& recording,
                                             const std::filesystem::path& profile_yaml,
                                             const std::filesystem::path& dbc = {});

}  // namespace zeus::itest
