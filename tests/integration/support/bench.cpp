#include "bench.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "zeus/envelope/checker.hpp"
#include "zeus/envelope/error.hpp"

namespace zeus::itest {

namespace {

std::filesystem::path profile_path(const BenchOptions& options) {
  return options.profile.empty()
             ? std::filesystem::path(ZEUS_SOURCE_DIR) / "daemon/profiles/zeus_dbw.yaml"
             : options.profile;
}

vehicle_adapter::SafetyProfile load_bench_profile(const BenchOptions& options) {
  vehicle::LoadOptions load;
  if (!options.dbc.empty()) load.dbc_override = options.dbc;
  auto profile = vehicle_adapter::load_profile(profile_path(options), load);
  if (!profile) throw std::runtime_error(profile.error_message());
  return std::move(profile).value();
}

}  // namespace

std::vector<std::string> envelope_violations(const std::filesystem::path& recording,
                                             const std::filesystem::path& profile_yaml,
                                             const std::filesystem::path& dbc) {
  std::vector<std::string> lines;
  try {
    const auto checker = envelope::make_checker(profile_yaml, dbc);
    for (const auto& v : checker.check(envelope::read_recording(recording)).violations) {
      lines.push_back(envelope::to_string(v));
    }
  } catch (const envelope::InputError& e) {
    lines.push_back(std::string("envelope checker: bad input: ") + e.what());
  }
  return lines;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

namespace {

// A fresh vbus per test, or the CAN bus ZEUS_ITEST_CAN_BUS names (a kernel vcan in tests/vm's
// guest: shared, so one test at a time).
std::string bench_bus(const std::string& test_name) {
  if (const char* bus = std::getenv("ZEUS_ITEST_CAN_BUS"); bus != nullptr && *bus != '\0') {
    return bus;
  }
  return "vbus:" + unique_bus_name(test_name);
}

}  // namespace

bool realtime_permitted() {
  static const bool permitted = [] {
    // SCHED_FIFO on a thread of our own (then dropped with it), and locked memory unbounded.
    bool fifo = false;
    std::thread probe([&] {
      sched_param param{};
      param.sched_priority = 1;
      fifo = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param) == 0;
    });
    probe.join();
    rlimit memlock{};
    const bool lock = ::geteuid() == 0 || (::getrlimit(RLIMIT_MEMLOCK, &memlock) == 0 &&
                                           memlock.rlim_cur == RLIM_INFINITY);
    return fifo && lock && std::filesystem::exists("/usr/bin/chrt");
  }();
  return permitted;
}

std::string realtime_note() {
  if (realtime_permitted()) return {};
  return "SCHED_FIFO or memory locking not permitted here (needs CAP_SYS_NICE and CAP_IPC_LOCK, "
         "or RLIMIT_RTPRIO and RLIMIT_MEMLOCK): zeusd, the simulator and the client run at "
         "nice -10, so load on this machine can disturb the timing this test measures";
}

std::vector<std::string> priority_prefix(int fifo_priority) {
  if (realtime_permitted()) return {"/usr/bin/chrt", "-f", std::to_string(fifo_priority)};
  return {"/usr/bin/nice", "-n", "-10"};
}

RealtimeThreadScope::RealtimeThreadScope() {
  if (!realtime_permitted()) return;
  sched_param old{};
  if (::pthread_getschedparam(::pthread_self(), &policy_, &old) != 0) return;
  priority_ = old.sched_priority;
  sched_param param{};
  param.sched_priority = kPeerRealtimePriority;
  changed_ = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param) == 0;
}

RealtimeThreadScope::~RealtimeThreadScope() {
  if (!changed_) return;
  sched_param old{};
  old.sched_priority = priority_;
  ::pthread_setschedparam(::pthread_self(), policy_, &old);
}

std::string Bench::missing_binaries() {
  std::string missing;
  for (const char* name : {"zeusd", "zeus-vehicle-sim", "zeus-itest-commander"}) {
    if (binary(name).empty()) missing += std::string(missing.empty() ? "" : ", ") + name;
  }
  return missing;
}

Bench::Bench(const std::string& test_name, BenchOptions options)
    : dir_(test_dir(test_name)),
      bus_uri_(bench_bus(test_name)),
      domain_(domain_lease_.id()),
      config_(dir_ / "zeusd.yaml"),
      profile_path_(profile_path(options)),
      dbc_path_(options.dbc),
      profile_(load_bench_profile(options)),
      check_envelope_(options.check_envelope) {
  realtime_ = options.realtime && realtime_permitted();
  if (options.realtime && !realtime_) std::fprintf(stderr, "note: %s\n", realtime_note().c_str());
  std::vector<std::string> sim_argv = {binary("zeus-vehicle-sim").string(),
                                       "--bus",
                                       bus_uri_,
                                       "--control",
                                       (dir_ / "sim.sock").string(),
                                       "--profile",
                                       profile_path_.string()};
  if (!options.dbc.empty()) sim_argv.insert(sim_argv.end(), {"--dbc", options.dbc.string()});
  sim_argv.insert(sim_argv.end(), options.sim_args.begin(), options.sim_args.end());
  if (options.realtime) {
    const auto prefix = priority_prefix();
    sim_argv.insert(sim_argv.begin(), prefix.begin(), prefix.end());
  }
  sim_ = std::make_unique<ChildProcess>(sim_argv, dir_ / "sim.log");
  control_ = std::make_unique<SimControl>(dir_ / "sim.sock", std::chrono::seconds(10));
  probe_ = std::make_unique<BusProbe>(bus_uri_, profile_.car.dbc);
  for (const auto& request : options.sim_requests) {
    if (const auto reply = control_->request(request); !reply.value("ok", false)) {
      throw std::runtime_error("simulator refused " + request.dump() + ": " + reply.dump());
    }
  }

  std::ofstream config(config_);
  config << "vehicle:\n  profile: " << profile_path_.string() << "\n"
         << (options.dbc.empty() ? "" : "  dbc: " + options.dbc.string() + "\n")
         << "can:\n  bus: \"" << bus_uri_ << "\"\n"
         << "link:\n  domain_id: " << domain_ << "\n"
         << "  stop_socket: \"" << (dir_ / "zeusd.sock").string() << "\"\n"
         << (options.identity.empty() ? std::string("  unsecured_anyone_may_command: true\n")
                                      : "  identity: \"" + options.identity.string() + "\"\n")
         << "control:\n  status_period_s: 0.5\n  shutdown_timeout_s: 15\n"
         << (realtime_ ? "  realtime_priority: " + std::to_string(kZeusdRealtimePriority) + "\n"
                       : std::string())
         << options.extra_yaml << "\n";
  config.close();
  zeusd_args_ = options.zeusd_args;
  recording_path_ = options.recording_path;
  if (options.start_zeusd) start_zeusd(options.wait_for_feedback);
}

void Bench::start_zeusd(bool wait_for_feedback) {
  ++zeusd_starts_;
  std::vector<std::string> argv = {binary("zeusd").string(), "--config", config_.string(),
                                   "--record", recording().string()};
  argv.insert(argv.end(), zeusd_args_.begin(), zeusd_args_.end());
  // zeusd schedules its own control path (control.realtime_priority); without it, nice -10.
  if (!realtime_) argv.insert(argv.begin(), {"/usr/bin/nice", "-n", "-10"});
  const std::string log_name =
      zeusd_starts_ == 1 ? "zeusd.log" : "zeusd." + std::to_string(zeusd_starts_) + ".log";
  zeusd_ = std::make_unique<ChildProcess>(argv, dir_ / log_name);
  if (!zeusd_->wait_for_log("started profile=", std::chrono::seconds(10))) {
    throw std::runtime_error("zeusd did not start:\n" + zeusd_->log());
  }
  // zeusd refuses to arm until it has heard every report message once; tests start from a
  // bench a user would see as running, not from the first milliseconds of zeusd's life.
  if (wait_for_feedback && !zeusd_->wait_for_log("feedback_complete ", std::chrono::seconds(10))) {
    throw std::runtime_error("zeusd never heard every report message:\n" + zeusd_->log());
  }
}

void Bench::restart_zeusd(bool wait_for_feedback) {
  if (zeusd_ && zeusd_->running()) throw std::logic_error("restart_zeusd: zeusd still runs");
  // The envelope checker reads one recording; the one before the restart ended mid-drive.
  if (check_envelope_) {
    for (const auto& line : envelope_violations(recording(), profile_path_)) {
      ADD_FAILURE() << "before the restart: " << line;
    }
  }
  start_zeusd(wait_for_feedback);
}

Bench::~Bench() {
  if (zeusd_) stop_zeusd_and_check_envelope();
  probe_.reset();
  control_.reset();
  if (sim_) {
    sim_->signal(SIGTERM);
    sim_->wait(std::chrono::seconds(5));
  }
}

void Bench::stop_zeusd_and_check_envelope() {
  if (!zeusd_) return;
  zeusd_->signal(SIGINT);
  zeusd_->wait(std::chrono::seconds(20));
  if (!check_envelope_) return;
  check_envelope_ = false;  // once per bench
  // The checker takes milliseconds; its full report stays beside the recording.
  const auto violations = envelope_violations(recording(), profile_path_, dbc_path_);
  std::ofstream report(dir_ / "envelope.txt");
  for (const auto& line : violations) report << line << '\n';
  if (violations.empty()) return;
  std::string text;
  for (std::size_t i = 0; i < violations.size() && i < 20; ++i) text += violations[i] + '\n';
  ADD_FAILURE() << "the envelope checker found " << violations.size() << " violation(s) in "
                << recording().string() << " (all of them in " << (dir_ / "envelope.txt").string()
                << "):\n"
                << text;
}

bool Bench::wait_for_mode(safety::Mode mode, std::chrono::milliseconds timeout) {
  return zeusd_->wait_for_log(std::string(" to=") + safety::to_string(mode) + " ", timeout);
}

bool Bench::wait_for_sim(const std::function<bool(const nlohmann::json&)>& pred,
                         std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (pred(control_->state())) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred(control_->state());
}

std::unique_ptr<ChildProcess> Bench::start_commander(const std::string& name,
                                                     std::vector<std::string> args) {
  std::vector<std::string> argv = {binary("zeus-itest-commander").string(), "--name", name, "--log",
                                   command_log(name).string()};
  argv.insert(argv.end(), args.begin(), args.end());
  if (realtime_) {
    const auto prefix = priority_prefix();
    argv.insert(argv.begin(), prefix.begin(), prefix.end());
  }
  return std::make_unique<ChildProcess>(argv, dir_ / (name + ".log"),
                                        std::vector<std::string>{domain_env()});
}

namespace {

std::vector<SentCommand> sent_commands(const std::filesystem::path& command_log) {
  static const std::regex line(R"(^sent seq=(\d+) wall_ns=(\d+) steer_rad=(\S+) accel_mps2=(\S+))");
  std::vector<SentCommand> sent;
  std::istringstream in(read_file(command_log));
  std::string text;
  while (std::getline(in, text)) {
    std::smatch m;
    if (std::regex_search(text, m, line)) {
      sent.push_back({std::stoull(m[1]), std::stoll(m[2]), std::stod(m[3]), std::stod(m[4])});
    }
  }
  return sent;
}

}  // namespace

std::optional<SentCommand> last_sent(const std::filesystem::path& command_log) {
  const auto sent = sent_commands(command_log);
  if (sent.empty()) return std::nullopt;
  return sent.back();
}

std::optional<SentCommand> sent_with_sequence(const std::filesystem::path& command_log,
                                              std::uint64_t sequence) {
  for (const auto& command : sent_commands(command_log)) {
    if (command.sequence == sequence) return command;
  }
  return std::nullopt;
}

std::optional<std::uint64_t> last_command_before(const std::string& zeusd_log, safety::Mode mode) {
  const std::regex line(std::string("transition from=\\S+ to=") + safety::to_string(mode) +
                        R"( event=\S+ last_command_sequence=(\d+))");
  std::optional<std::uint64_t> sequence;
  std::istringstream in(zeusd_log);
  std::string text;
  while (std::getline(in, text)) {
    std::smatch m;
    if (std::regex_search(text, m, line)) sequence = std::stoull(m[1]);
  }
  return sequence;
}

namespace {
// The first accel command frame after the last command that departs from the commanded accel
// downwards: the safe-stop ramp. It is jerk-limited over the time since the previous frame, so
// when the watchdog step comes 1-2 ms after a tick the first frame is only ~0.005-0.01 m/s^2
// lower: any step of at least the signal's resolution (0.001) counts.
std::optional<std::int64_t> first_safe_stop_frame(Bench& bench, const SentCommand& last) {
  for (const auto& s : bench.probe().signal("DBW_AccelCmd", "AccelCmd", last.wall_ns)) {
    if (s.value < last.accel_mps2 - 0.0005) return s.stamp_ns;
  }
  return std::nullopt;
}

}  // namespace

void expect_safe_stop_after_losing_the_commander(Bench& bench, const std::string& name,
                                                 double deadline_ms) {
  using namespace std::chrono_literals;
  std::this_thread::sleep_for(300ms);  // let the frames after the loss be recorded
  ASSERT_TRUE(bench.wait_for_mode(safety::Mode::kSafeStop, 2s)) << bench.zeusd().log();
  // The last valid command is the newest one zeusd held, matched by sequence in the client's
  // log (written before each send, so a kill right after a send cannot hide it).
  const auto sequence = last_command_before(bench.zeusd().log(), safety::Mode::kSafeStop);
  ASSERT_TRUE(sequence.has_value()) << bench.zeusd().log();
  const auto last = sent_with_sequence(bench.command_log(name), *sequence);
  ASSERT_TRUE(last.has_value()) << "command #" << *sequence << " is not in the client's log\n"
                                << read_file(bench.command_log(name));
  const auto first = first_safe_stop_frame(bench, *last);
  ASSERT_TRUE(first.has_value()) << "no safe-stop frame on the bus";
  const double latency_ms = static_cast<double>(*first - last->wall_ns) / 1e6;
  ::testing::Test::RecordProperty("safe_stop_latency_ms", std::to_string(latency_ms));
  std::printf("first safe-stop frame %.1f ms after the last valid command\n", latency_ms);
  EXPECT_LE(latency_ms, deadline_ms);
  EXPECT_GT(latency_ms, 50.0) << "safe stop before the watchdog could have fired?";
  // Standstill, then Park, then STANDBY (stop complete).
  EXPECT_TRUE(bench.wait_for_sim(
      [](const auto& s) { return std::abs(s.value("speed_mps", 0.0)) < 0.05; }, 10s))
      << bench.control().state().dump();
  EXPECT_TRUE(bench.wait_for_sim(
      [](const auto& s) { return s.value("gear", std::string()) == "park"; }, 10s))
      << bench.control().state().dump();
  EXPECT_TRUE(bench.wait_for_mode(safety::Mode::kStandby, 10s)) << bench.zeusd().log();
}

}  // namespace zeus::itest
