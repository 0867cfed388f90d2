// zeus-record: records a zeus DDS domain into MCAP files (every rt/ topic of a known ROS 2 type,
// with its schema and the CDR payload as sent) and, with --can, every frame on CAN buses as a
// listener sees them, rotating by size, until Ctrl-C or --duration. A secured car is recorded
// with an identity (--identity): an unsecured participant sees none of its topics.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>
#include <vector>

#include "zeus/can/open_bus.hpp"
#include "zeus/hal/cli_tool.hpp"
#include "zeus/interface/dds_config.hpp"
#include "zeus/interface/recorder.hpp"

namespace {

constexpr const char* kExamples = R"(Examples:
  zeus-record recordings/                    # domain 0 (or ZEUS_DDS_DOMAIN) until Ctrl-C
  zeus-record recordings/ --domain 7 --duration 60 --rotate-mb 256
  zeus-record recordings/ --can vbus:bench --can socketcan:vcan0 --compression lz4
  zeus-record recordings/ --identity keys/identities/logger   # a secured car (observer role)
Files: DIR/<prefix>_000.mcap, _001, ... (open them in Foxglove or with the mcap CLI).
CAN frames are on channel can/<bus name>, each marked R: a listener sends nothing of its own.
Exit status: 0 ok, 1 recording errors, 2 usage errors.
)";

// Every frame of one bus into the recording, on a thread of its own until `stop`.
class BusListener {
 public:
  BusListener(const std::string& uri, zeus::interface::Recorder& recorder)
      : bus_(zeus::can::open_bus(uri)), thread_([this, &recorder] {
          while (!stop_) {
            const auto frame = bus_->receive(std::chrono::milliseconds(50));
            if (frame) recorder.record_can_frame(bus_->name(), *frame, false);
          }
        }) {}
  ~BusListener() {
    stop_ = true;
    thread_.join();
  }
  BusListener(const BusListener&) = delete;
  BusListener& operator=(const BusListener&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::unique_ptr<zeus::can::CanBus> bus_;
  std::thread thread_;
};

int run(int argc, char** argv) {
  CLI::App app{"zeus-record: record a zeus DDS domain into MCAP files"};
  zeus::hal::cli::describe(app, "zeus-record", ZEUS_VERSION, kExamples);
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
  std::string compression = "zstd";
  app.add_option("--compression", compression, "chunk compression: zstd (default), lz4 or none")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}));
  std::vector<std::string> buses;
  app.add_option("--can", buses, "also record every frame on this bus (vbus:NAME, socketcan:IF)");
  std::string identity = zeus::interface::identity_from_env();
  app.add_option("--identity", identity,
                 "DDS Security identity directory (`zeusctl keys issue NAME --role observer`; "
                 "default: ZEUS_IDENTITY): a secured car's topics reach only an authenticated "
                 "participant permitted to read them, so without one nothing of it is recorded");
  if (const auto status = zeus::hal::cli::parse(app, argc, argv)) return *status;
  for (const auto& uri : buses) {
    try {
      zeus::can::parse_bus_uri(uri);
    } catch (const zeus::can::BusError& e) {
      std::cerr << "zeus-record: --can: " << e.what() << "\n";
      return zeus::hal::cli::kUsageError;
    }
  }
  config.dir = dir;
  config.rotate_bytes = static_cast<std::uint64_t>(rotate_mb * 1024 * 1024);
  config.compression = zeus::hal::parse_mcap_compression(compression);
  config.dds.domain_id =
      domain >= 0 ? static_cast<std::uint32_t>(domain) : zeus::interface::domain_from_env(0);
  config.dds.identity = identity;
  zeus::hal::cli::stop_on_signals();
  zeus::interface::Recorder recorder(config);
  std::vector<std::unique_ptr<BusListener>> listeners;
  for (const auto& uri : buses) listeners.push_back(std::make_unique<BusListener>(uri, recorder));
  const auto start = std::chrono::steady_clock::now();
  while (!zeus::hal::cli::stop_requested() &&
         (duration_s <= 0.0 ||
          std::chrono::steady_clock::now() - start < std::chrono::duration<double>(duration_s)))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  listeners.clear();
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
  return zeus::hal::cli::main_of("zeus-record", [&] { return run(argc, argv); });
}
