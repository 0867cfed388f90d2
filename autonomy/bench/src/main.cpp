// zeus-bench: what `./zeus bench` runs (see docs/bench.md). Flags: zeus-bench --help.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <thread>

#include "zeus/bench/console.hpp"
#include "zeus/bench/observer.hpp"
#include "zeus/bench/options.hpp"
#include "zeus/bench/plan.hpp"
#include "zeus/bench/report.hpp"
#include "zeus/bench/resources.hpp"
#include "zeus/bench/scenario.hpp"
#include "zeus/bench/stepper.hpp"
#include "zeus/bench/supervisor.hpp"
#include "zeus/hal/config_error.hpp"

namespace {

using namespace std::chrono_literals;
using namespace zeus::bench;
namespace fs = std::filesystem;

fs::path own_bin_dir() {
  return fs::read_symlink("/proc/self/exe").parent_path();
}

std::string utc_stamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y%m%dT%H%M%SZ", &tm);
  return text;
}

std::string last_line(const fs::path& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

int run_bench(const BenchOptions& options, const BenchScenario& scenario) {
  const auto& route = scenario.route;
  Console console;
  const Paths paths{own_bin_dir(), ZEUS_SOURCE_DIR,
                    own_bin_dir().parent_path() / "bench-session" /
                        fmt::format("{}-{}", utc_stamp(), ::getpid())};
  fs::create_directories(paths.run_dir);
  console.open_log(paths.run_dir / "bench.log");

  std::unique_ptr<DomainLease> domain;
  try {
    domain = std::make_unique<DomainLease>(options.domain);
  } catch (const ResourceError& e) {
    console.warnf("{}", e.what());
    return 1;
  }
  if (options.port_base) {
    const std::pair<Proto, const char*> uses[] = {{Proto::kTcp, "simulated GNSS"},
                                                  {Proto::kUdp, "simulated LIDAR's data"},
                                                  {Proto::kUdp, "simulated LIDAR's position"},
                                                  {Proto::kTcp, "simulated camera"}};
    for (int i = 0; i < 4; ++i) {
      const auto port = static_cast<std::uint16_t>(*options.port_base + i);
      if (port_taken(uses[i].first, port)) {
        console.warnf(
            "port {} for the {} (--port-base {}) is taken on this host; choose another "
            "base "
            "or leave --port-base/ZEUS_BENCH_PORT_BASE unset to use free ports",
            port, uses[i].second, *options.port_base);
        return 1;
      }
    }
  }
  const std::string bus = options.bus.empty() ? fmt::format("bench-{}", ::getpid()) : options.bus;
  // The client reads a route file: the scenario's route, written out in the map's frame.
  const auto route_file = paths.run_dir / "route.yaml";
  write_route_file(route, route_file);
  std::optional<BenchKeys> keys;
  if (options.secure) {
    try {
      keys = make_bench_keys(paths, paths.run_dir / "keys");
    } catch (const std::exception& e) {
      console.warnf("{}", e.what());
      return 1;
    }
  }
  const Plan plan = make_plan(options, paths, domain->id(), bus, scenario, route_file, keys);
  ::setenv("ZEUS_DDS_DOMAIN", std::to_string(domain->id()).c_str(), 1);

  Supervisor supervisor(console, paths.run_dir);
  console.sayf("bus {}, DDS domain {} (held for this bench), profile {}, logs in {}", plan.bus_uri,
               domain->id(), options.profile, paths.run_dir.string());
  console.sayf("world: zeus-sim runs {} (LIDAR {}, camera at {:g} Hz{})", scenario.file.string(),
               scenario.rig.lidar_model, scenario.rig.camera_rate_hz,
               scenario.rig.file ? ", rig " + scenario.rig.file->string() : "");
  if (keys)
    console.sayf("secured link: keys in {}; zeusd is {}, the client {}, this view {}",
                 (paths.run_dir / "keys").string(), keys->zeusd.filename().string(),
                 keys->client.filename().string(), keys->observer.filename().string());
  for (const auto& m : plan.missing) console.warn(m);
  if (!plan.zeusd.argv.empty() && !plan.realtime)
    console.warn(
        "zeusd runs at normal scheduling: SCHED_FIFO or memory locking is not permitted here, "
        "so load beside the bench can stall it into a safe stop");

  RunFacts facts;
  bool client_done = false;
  const auto started = std::chrono::steady_clock::now();
  Observer observer(route, plan.truth, started, plan.sim_control);
  std::unique_ptr<Stepper> stepper;  // a lockstep world's clock
  int status = 0;
  try {
    for (const auto& d : plan.devices) supervisor.start(d);
    if (options.lockstep && !plan.sim_control.empty())
      stepper = std::make_unique<Stepper>(plan.sim_control, std::chrono::milliseconds(10),
                                          plan.realtime ? plan.sim_realtime_priority : 0);
    if (!plan.zeusd.argv.empty()) {
      std::ofstream(paths.run_dir / "zeusd.yaml") << plan.zeusd_config;
      supervisor.start(plan.zeusd);
    }
    observer.connect(plan.stop_socket, keys ? keys->observer.string() : "");
    facts.client_result = "not started";
    Supervisor::Hooks hooks;
    hooks.on_exit = [&](const ExitInfo& e) {
      observer.note("exit", e.name + " " + e.describe);
      if (e.name == "autonomy") {
        client_done = true;
        facts.client_result = fmt::format("{} ({})", e.describe, last_line(e.log));
        facts.route_complete = last_line(e.log).rfind("route complete", 0) == 0;
      }
      if (e.expected) {
        console.sayf("autonomy client finished ({}; its output: {}): {}", e.describe,
                     e.log.string(), last_line(e.log));
        console.sayf("the car is free: drive by hand with  ZEUS_DDS_DOMAIN={} {}/zeusctl shell",
                     domain->id(), paths.bin.string());
        return;
      }
      facts.child_failures.push_back(e.name + " " + e.describe);
      console.warnf("{} exited unexpectedly ({}); the last lines of {}:\n{}", e.name, e.describe,
                    e.log.string(), e.log_tail);
    };
    hooks.tick = [&] {
      observer.poll();
      if (options.headless || !console.terminal()) {
        console.line(observer.status_line());
      } else {
        console.draw_block(observer.view_block());
      }
    };
    // A moment for zeusd and the simulators to come up (an early death ends the bench here).
    auto cause = supervisor.run(1.5s, hooks);
    if (cause == StopCause::kDuration) {
      if (!plan.client.argv.empty()) {
        supervisor.start(plan.client);
        facts.client_result = "still running when the bench stopped";
        console.sayf("autonomy client: {}", plan.client_words);
      }
      console.sayf("stop it by hand without DDS: {}/zeusctl estop --local --socket {}",
                   paths.bin.string(), plan.stop_socket.string());
      if (!options.headless && console.terminal())
        console.say("live view below; Ctrl-C ends the bench");
      hooks.stop_when = [&] { return options.headless && options.duration_s == 0 && client_done; };
      std::optional<std::chrono::duration<double>> duration;
      if (options.duration_s > 0)
        duration = std::chrono::duration<double>(options.duration_s - 1.5);
      cause = supervisor.run(duration, hooks);
    }
    const char* words[] = {"signal",       "closed stdout",   "duration",
                           "a child died", "client finished", "client finished"};
    std::string detail = supervisor.stop_detail();
    if (cause == StopCause::kAsked) detail = "headless run, the client is done";
    if (cause == StopCause::kDuration)
      detail = fmt::format("--duration {:g} s elapsed", options.duration_s);
    facts.stop_cause = fmt::format("{}: {}", words[static_cast<int>(cause)], detail);
    console.sayf("stopping the bench ({})", facts.stop_cause);
    if (cause == StopCause::kChildDied) status = 1;
  } catch (const std::exception& e) {
    console.warnf("{}", e.what());
    status = 1;
  }
  // A lockstep world keeps stepping while zeusd stops (it brings the car to a standstill).
  supervisor.stop_all();
  if (stepper) {
    facts.lockstep = stepper->figures();
    stepper.reset();
  }
  std::string judge_problem;
  if (!plan.judge_json.empty() && !observer.read_final_judge(plan.judge_json, judge_problem))
    console.warn(judge_problem);
  observer.poll();
  facts.duration_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  console.say("summary:");
  for (const auto& l : summarize(observer, facts, paths.run_dir / "summary.json"))
    console.line("  " + l);
  std::string problem;
  const auto png = paths.run_dir / "path.png";
  if (plot_run(observer, scenario.map, png, problem)) console.sayf("driven path: {}", png.string());
  if (!problem.empty()) console.warn(problem);
  console.sayf("logs kept in {}", paths.run_dir.string());
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  block_supervisor_signals();  // before the map reader's threads exist
  BenchOptions options;
  try {
    options = parse_options(std::vector<std::string>(argv + 1, argv + argc), bench_environment());
  } catch (const UsageError& e) {
    std::cerr << "zeus-bench: " << e.what() << "\n";
    return 2;
  }
  if (options.help) {
    std::cout << usage_text();
    return 0;
  }
  if (options.list_flags) {
    for (const auto& f : flag_table())
      std::cout << f.name << (f.takes_value ? " value\n" : " flag\n");
    return 0;
  }
  if (options.scenario.empty())
    options.scenario = fs::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data/scenarios/default.yaml";
  std::optional<BenchScenario> scenario;
  try {
    scenario = load_scenario(options.scenario, options.rig);
  } catch (const std::exception& e) {  // hal::ConfigError, MapError, CalibrationError: the place
    std::cerr << "zeus-bench: --scenario: " << e.what() << "\n";
    return 2;
  }
  const auto profile = fs::path(ZEUS_SOURCE_DIR) / "daemon/profiles" / (options.profile + ".yaml");
  if (!fs::is_regular_file(profile)) {
    std::cerr << "zeus-bench: --profile " << options.profile << ": no " << profile.string() << "\n";
    return 2;
  }
  if (!options.can.empty()) {
    if (const auto problem = can_interface_problem(options.can); !problem.empty()) {
      std::cerr << "zeus-bench: --can " << options.can << ": " << problem << "\n";
      return 2;
    }
  }
  if (options.check_args) return 0;
  return run_bench(options, *scenario);
}
