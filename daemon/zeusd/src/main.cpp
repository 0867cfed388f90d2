// zeusd — the zeus safety daemon. See docs/zeusd.md.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "zeus/daemon/config.hpp"
#include "zeus/daemon/daemon.hpp"
#include "zeus/daemon/logging.hpp"
#include "zeus/daemon/realtime.hpp"

namespace {

int run(int argc, char** argv) {
  // Before any thread exists (the logger's is the first).
  if (const int e = zeus::daemon::limit_thread_stacks(); e != 0)
    std::fprintf(stderr, "zeusd: threads keep the default stack size: %s\n", std::strerror(e));
  CLI::App app{
      "zeusd: owns the vehicle CAN bus and sensor drivers, accepts autonomy commands "
      "only through the safety core"};
  std::string config_path;
  std::string bus_override;
  std::string record_path;
  std::string dbc_override;
  std::string record_mcap_dir;
  std::string log_level;
  long long domain_override = -1;
  bool check_only = false;
  app.set_version_flag("--version", std::string("zeusd ") + ZEUS_VERSION);
  app.add_option("-c,--config", config_path, "zeusd.yaml (see daemon/config/zeusd.yaml)")
      ->required();
  app.add_option("--bus", bus_override, "override can.bus (vbus:NAME | socketcan:IFACE)");
  app.add_option("--dbc", dbc_override, "override vehicle.dbc (the vehicle profile's DBC file)");
  app.add_option("--domain", domain_override, "override link.domain_id")->check(CLI::Range(0, 232));
  app.add_option("--record", record_path, "record the bus to this candump -L log from start-up");
  app.add_option("--record-mcap", record_mcap_dir,
                 "also record the rt/ topics and the bus into MCAP files in this directory");
  app.add_option("--log-level", log_level, "override log.level");
  app.add_flag("--check", check_only, "validate config, profile and DBC, then exit");
  CLI11_PARSE(app, argc, argv);

  zeus::daemon::DaemonConfig config;
  try {
    config = zeus::daemon::load_config(config_path);
    if (!bus_override.empty()) config.bus_uri = bus_override;
    if (!dbc_override.empty()) config.dbc = dbc_override;
    if (domain_override >= 0) config.link.domain_id = static_cast<std::uint32_t>(domain_override);
    if (!log_level.empty()) config.log.level = log_level;
    zeus::daemon::setup_logging(config.log.level, config.log.format);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zeusd: config error: %s\n", e.what());
    return 2;
  }
  // The logger writes from its own thread: every exit path drains it first.
  const int rc = [&] {
    try {
      zeus::daemon::Daemon daemon(config, {record_path, record_mcap_dir});
      if (check_only) {
        spdlog::info("config_ok config={}", config_path);
        return 0;
      }
      return daemon.run();
    } catch (const zeus::daemon::StartupError& e) {
      spdlog::critical("startup_failed {}", e.what());
      return 2;
    } catch (const std::exception& e) {
      spdlog::critical("fatal_error {}", e.what());
      return 1;
    }
  }();
  zeus::daemon::flush_logging();
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (...) {  // nothing to stop yet, or already stopped: say so and leave
    std::fputs("zeusd: unexpected error\n", stderr);
    return 1;
  }
}
