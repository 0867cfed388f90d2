#include "zeus/lidar/lidar_driver.hpp"

#include <utility>

#include "zeus/lidar/packet_source.hpp"

namespace zeus::lidar {
namespace {

using Loop = hal::ReadingLoop<PointCloud>;

// The LIDAR's part of the reading loop: packets from the source into the scanner, whose
// revolutions the loop hands on. The scanner outlives reopens (a revolution may span one).
class LidarReader final : public Loop::Reader {
 public:
  LidarReader(LidarDriverConfig config, Loop::Context& loop)
      : config_(std::move(config)), scanner_(config_.scanner, [&loop](PointCloud&& cloud) {
          const std::uint32_t lost = cloud.lost_packets;
          loop.deliver(std::move(cloud), loop.now(), lost);
        }) {}

  void open(Loop::Context& loop) override {
    try {
      source_ = open_packet_source(config_.source);
    } catch (const ReplayError& e) {
      // A capture that cannot be read is read no better the next time: report it and end.
      loop.error(e.what());
      unreadable_ = true;
    }
    last_packet_ns_ = loop.now();
  }

  hal::ReadStep read(Loop::Context& loop) override {
    if (unreadable_) return hal::ReadStep::kFinished;
    if (!source_->next(packet_, 100)) {
      if (source_->finished()) {
        scanner_.flush();
        if (const std::string damage = source_->damage(); !damage.empty()) loop.error(damage);
        return hal::ReadStep::kFinished;
      }
      if (loop.now() - last_packet_ns_ >
          std::int64_t{config_.reopen_after_silence_ms} * 1'000'000) {
        loop.note(source_->describe() + ": silent for " +
                  std::to_string(config_.reopen_after_silence_ms) + " ms, reopening");
        return hal::ReadStep::kReopen;
      }
      return hal::ReadStep::kContinue;
    }
    last_packet_ns_ = loop.now();
    if (packet_.port == PacketPort::kData) {
      scanner_.on_data_packet(packet_.payload, packet_.receive_utc_ns);
    } else {
      scanner_.on_position_packet(packet_.payload, packet_.receive_utc_ns);
    }
    const ScannerStats& stats = scanner_.stats();
    if (stats.rejected != seen_rejects_) {
      seen_rejects_ = stats.rejected;
      loop.note(stats.last_error);
    }
    loop.set_device_counts(stats.rejected, stats.lost_packets);
    return hal::ReadStep::kContinue;
  }

  void close() override { source_.reset(); }

 private:
  const LidarDriverConfig config_;
  LidarScanner scanner_;
  std::unique_ptr<PacketSource> source_;
  bool unreadable_ = false;  // a replay that could not be opened: the loop ends
  SourcePacket packet_;
  std::int64_t last_packet_ns_ = 0;
  std::uint64_t seen_rejects_ = 0;
};

hal::ReadingLoopConfig loop_config(const LidarDriverConfig& config) {
  hal::ReadingLoopConfig c;
  c.name = config.name;
  c.expected_rate_hz = config.expected_rate_hz;
  c.queue_depth = config.queue_depth;
  c.reopen_backoff_ms = config.reopen_backoff_ms;
  c.hung_after_ms = config.hung_after_ms;
  c.thread = "driver thread";
  c.sample = "cloud";
  c.monotonic_ns = config.monotonic_ns;
  return c;
}

// Fails at configuration time, not on the thread, if model and calibration disagree.
hal::ReadingLoopConfig checked_loop_config(const LidarDriverConfig& config) {
  LidarScanner probe(config.scanner, {});
  return loop_config(config);
}

}  // namespace

LidarDriver::LidarDriver(const LidarDriverConfig& config, CloudCallback on_cloud)
    : Loop(
          checked_loop_config(config),
          [config](Loop::Context& context) {
            return std::make_unique<LidarReader>(config, context);
          },
          std::move(on_cloud)) {}

}  // namespace zeus::lidar
