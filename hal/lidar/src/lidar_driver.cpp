#include "zeus/lidar/lidar_driver.hpp"

#include <atomic>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include "zeus/hal/abandonable_thread.hpp"
#include "zeus/hal/bounded_queue.hpp"
#include "zeus/lidar/packet_source.hpp"

namespace zeus::lidar {

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct LidarDriver::State {
  LidarDriverConfig config;
  CloudCallback on_cloud;
  std::atomic<bool> stop{false};
  std::atomic<bool> running{false};
  std::atomic<bool> finished{false};
  std::atomic<std::int64_t> heartbeat_ns{0};
  std::atomic<std::int64_t> started_ns{0};
  hal::AbandonableThread thread;

  std::optional<hal::BoundedQueue<CloudPtr>> queue;  // sized from config in the constructor

  mutable std::mutex mutex;                                   // guards everything below
  std::deque<std::pair<std::int64_t, std::uint32_t>> recent;  // (monotonic ns, lost packets)
  std::int64_t last_cloud_ns = 0;
  std::uint64_t clouds = 0;
  std::uint64_t scanner_errors = 0, source_errors = 0, callback_errors = 0;
  std::uint64_t lost_packets = 0;
  std::string detail;

  std::int64_t now() const { return config.monotonic_ns ? config.monotonic_ns() : steady_now_ns(); }

  void set_detail(std::string text) {
    std::lock_guard lock(mutex);
    detail = std::move(text);
  }

  void deliver(PointCloud&& cloud) {
    auto shared = std::make_shared<const PointCloud>(std::move(cloud));
    const std::int64_t t = now();
    {
      std::lock_guard lock(mutex);
      last_cloud_ns = t;
      ++clouds;
      recent.emplace_back(t, shared->lost_packets);
      while (!recent.empty() && recent.front().first < t - 1'000'000'000) recent.pop_front();
    }
    queue->push(shared);
    if (on_cloud) {
      try {
        on_cloud(shared);
      } catch (const std::exception& e) {
        std::lock_guard lock(mutex);
        ++callback_errors;
        detail = std::string("cloud callback threw: ") + e.what();
      }
    }
  }

  // Sleeps up to ms, waking early on stop.
  void pause(int ms) {
    for (int slept = 0; slept < ms && !stop; slept += 20)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  void run(LidarScanner& scanner) {
    std::unique_ptr<PacketSource> source;
    SourcePacket packet;
    std::int64_t last_packet_ns = now();
    std::uint64_t seen_rejects = 0;
    while (!stop) {
      heartbeat_ns = now();
      if (!source) {
        try {
          source = open_packet_source(config.source);
          last_packet_ns = now();
        } catch (const std::exception& e) {
          {
            std::lock_guard lock(mutex);
            ++source_errors;
            detail = e.what();
          }
          pause(config.reopen_backoff_ms);
          continue;
        }
      }
      bool got = false;
      try {
        got = source->next(packet, 100);
      } catch (const std::exception& e) {
        {
          std::lock_guard lock(mutex);
          ++source_errors;
          detail = e.what();
        }
        source.reset();
        pause(config.reopen_backoff_ms);
        continue;
      }
      if (!got) {
        if (source->finished()) {
          scanner.flush();
          finished = true;
          queue->finish();  // wakes a consumer waiting in pop()
          break;
        }
        if (now() - last_packet_ns > std::int64_t{config.reopen_after_silence_ms} * 1'000'000) {
          set_detail(source->describe() + ": silent for " +
                     std::to_string(config.reopen_after_silence_ms) + " ms, reopening");
          source.reset();
        }
        continue;
      }
      last_packet_ns = now();
      if (packet.port == PacketPort::kData) {
        scanner.on_data_packet(packet.payload, packet.receive_utc_ns);
      } else {
        scanner.on_position_packet(packet.payload, packet.receive_utc_ns);
      }
      const ScannerStats& stats = scanner.stats();
      if (stats.rejected != seen_rejects) {
        seen_rejects = stats.rejected;
        std::lock_guard lock(mutex);
        scanner_errors = stats.rejected;
        detail = stats.last_error;
      }
      std::lock_guard lock(mutex);
      lost_packets = stats.lost_packets;
    }
  }
};

LidarDriver::LidarDriver(LidarDriverConfig config, CloudCallback on_cloud)
    : state_(std::make_shared<State>()) {
  state_->config = std::move(config);
  state_->on_cloud = std::move(on_cloud);
  state_->queue.emplace(state_->config.queue_depth);
  // Fail at configuration time, not on the thread, if model and calibration disagree.
  LidarScanner probe(state_->config.scanner, {});
}

LidarDriver::~LidarDriver() {
  stop();
}

void LidarDriver::start() {
  if (state_->running) return;
  state_->stop = false;
  state_->finished = false;
  state_->queue->restart();
  state_->running = true;
  state_->heartbeat_ns = state_->now();
  state_->started_ns = state_->heartbeat_ns.load();
  std::shared_ptr<State> state = state_;
  state_->thread.start([state] {
    try {
      LidarScanner scanner(state->config.scanner,
                           [&](PointCloud&& cloud) { state->deliver(std::move(cloud)); });
      state->run(scanner);
    } catch (const std::exception& e) {
      state->set_detail(std::string("driver thread stopped: ") + e.what());
    }
    state->running = false;
  });
}

void LidarDriver::stop(std::chrono::milliseconds timeout) {
  if (!state_->thread.joinable()) return;
  state_->stop = true;
  if (!state_->thread.finish(timeout)) {
    state_->set_detail("driver thread did not stop within " + std::to_string(timeout.count()) +
                       " ms; detached");
  }
  state_->running = false;
}

CloudPtr LidarDriver::pop(std::chrono::milliseconds timeout) {
  return state_->queue->pop(timeout).value_or(nullptr);
}

bool LidarDriver::finished() const {
  return state_->finished;
}

hal::DriverHealth LidarDriver::health() const {
  return health(state_->now());
}

hal::DriverHealth LidarDriver::health(std::int64_t now_ns) const {
  const State& s = *state_;
  hal::DriverHealth h;
  h.name = s.config.name;
  h.expected_rate_hz = s.config.expected_rate_hz;
  std::uint32_t lost_recent = 0;
  std::size_t clouds_recent = 0;
  {
    std::lock_guard lock(s.mutex);
    h.last_sample_ns = s.last_cloud_ns;
    h.samples = s.clouds;
    h.errors = s.scanner_errors + s.source_errors + s.callback_errors;
    h.drops = s.lost_packets + s.queue->drops();
    h.detail = s.detail;
    for (const auto& [t, lost] : s.recent)
      if (t >= now_ns - 1'000'000'000 && t <= now_ns) {
        ++clouds_recent;
        lost_recent += lost;
      }
  }
  h.measured_rate_hz = static_cast<double>(clouds_recent);
  hal::judge_reading_thread(
      h,
      {s.running, s.finished, s.started_ns, s.heartbeat_ns,
       std::int64_t{s.config.hung_after_ms} * 1'000'000, "driver thread unresponsive"},
      now_ns, /*lossy=*/lost_recent > 0);
  return h;
}

}  // namespace zeus::lidar
