#include "bench.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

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

std::string Bench::missing_binaries() {
  std::string missing;
  for (const char* name : {"zeusd", "zeus-vehicle-sim", "zeus-itest-commander"}) {
    if (binary(name).empty()) missing += std::string(missing.empty() ? "" : ", ") + name;
  }
  return missing;
}

Bench::Bench(const std::string& test_name, BenchOptions options)
    : dir_(test_dir(test_name)),
      bus_uri_("vbus:" + unique_bus_name(test_name)),
      domain_(domain_lease_.id()),
      config_(dir_ / "zeusd.yaml"),
      profile_path_(profile_path(options)),
      dbc_path_(options.dbc),
      profile_(load_bench_profile(options)),
      check_envelope_(options.check_envelope) {
  std::vector<std::string> sim_argv = {binary("zeus-vehicle-sim").string(),
                                       "--bus",
                                       bus_uri_,
                                       "--control",
                                       (dir_ / "sim.sock").string(),
                                       "--profile",
                                       profile_path_.string()};
  if (!options.dbc.empty()) sim_argv.insert(sim_argv.end(), {"--dbc", options.dbc.string()});
  sim_argv.insert(sim_argv.end(), options.sim_args.begin(), options.sim_args.end());
  sim_ = std::make_unique<ChildProcess>(sim_argv, dir_ / "sim.log");
  sim_->set_nice(-10);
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
         << "control:\n  status_period_s: 0.5\n  shutdown_timeout_s: 15\n"
         << options.extra_yaml << "\n";
  config.close();
  if (options.start_zeusd) {
    std::vector<std::string> argv = {binary("zeusd").string(), "--config", config_.string(),
                                     "--record", recording().string()};
    argv.insert(argv.end(), options.zeusd_args.begin(), options.zeusd_args.end());
    zeusd_ = std::make_unique<ChildProcess>(argv, dir_ / "zeusd.log");
    zeusd_->set_nice(-10);
    if (!zeusd_->wait_for_log("started profile=", std::chrono::seconds(10))) {
      throw std::runtime_error("zeusd did not start:\n" + zeusd_->log());
    }
    // zeusd refuses to arm until it has heard every report message once; tests start from a
    // bench a user would see as running, not from the first milliseconds of zeusd's life.
    if (options.wait_for_feedback &&
        !zeusd_->wait_for_log("feedback_complete ", std::chrono::seconds(10))) {
      throw std::runtime_error("zeusd never heard every report message:\n" + zeusd_->log());
    }
  }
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

}  // namespace zeus::itest
