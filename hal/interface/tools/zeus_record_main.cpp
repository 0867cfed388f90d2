// zeus-record: records a zeus DDS domain into MCAP files (every rt/ topic of a known ROS 2 type,
// with its schema and the CDR payload as sent), rotating by size, until Ctrl-C or --duration.
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <thread>

#include "zeus/interface/recorder.hpp"

namespace {

std::atomic<bool> g_stop{false};

void on_signal(int) {
  g_stop = true;
}

constexpr const char* kExamples = R"(Examples:
  zeus-record recordings/                    # domain 0 (or ZEUS_DDS_DOMAIN) until Ctrl-C
  zeus-record recordings/ --domain 7 --duration 60 --rotate-mb 256
Files: DIR/<prefix>_000.mcap, _001, ... (open them in Foxglove or with the mcap CLI).
Exit status: 0 ok, 1 recording errors, 2 usage errors.
)";

int run(int argc, char** argv) {
  CLI::App app{"zeus-record: record a zeus DDS domain into MCAP files"};
  app.footer(kExamples);
  app.set_version_flag("--version", std::string("zeus-record ") + ZEUS_VERSION);
  zeus::interface::RecorderConfig config;
  std::string dir;
  long long domain = -1;
  double duration_s = 0.0;
  double rotate_mb = 512.0;
  app.add_option("DIR", dir, "directory the files go to (created if missing)")->required();
  app.add_option("--domain", domain, "DDS domain (default: ZEUS_DDS_DOMAIN or 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--duration", duration_s, "stop after this many seconds (default: Ctrl-C)")
      ->check(CLI::PositiveNumber);
  app.add_option("--rotate-mb", rotate_mb, "start a new file past this size (MiB)")
      ->check(CLI::Range(1.0, 1e6));
  app.add_option("--prefix", config.prefix, "file name prefix (default: zeus)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);
    return status == 0 ? 0 : 2;
  }
  config.dir = dir;
  config.rotate_bytes = static_cast<std::uint64_t>(rotate_mb * 1024 * 1024);
  config.dds.domain_id =
      domain >= 0 ? static_cast<std::uint32_t>(domain) : zeus::interface::domain_from_env(0);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  zeus::interface::Recorder recorder(config);
  const auto start = std::chrono::steady_clock::now();
  while (!g_stop && (duration_s <= 0.0 || std::chrono::steady_clock::now() - start <
                                              std::chrono::duration<double>(duration_s)))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  recorder.stop();
  const zeus::interface::RecorderStats stats = recorder.stats();
  for (const auto& [topic, count] : stats.per_topic)
    std::printf("%-48s %llu\n", topic.c_str(), static_cast<unsigned long long>(count));
  for (const auto& file : stats.files) std::printf("wrote %s\n", file.c_str());
  std::printf("%llu messages, %llu bytes\n", static_cast<unsigned long long>(stats.messages),
              static_cast<unsigned long long>(stats.bytes));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "zeus-record: " << e.what() << "\n";
    return 1;
  }
}
