#include "zeus/gnss/gnss_driver.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <array>
#include <cmath>

namespace zeus::gnss {
namespace {
constexpr std::size_t kReadChunk = 4096;
constexpr std::size_t kMaxReadsPerPoll = 64;  // bounded work per call keeps an epoll loop fair
}  // namespace

GnssDriver::GnssDriver(GnssDriverConfig config, Callback callback, Clock clock)
    : config_(std::move(config)),
      callback_(std::move(callback)),
      clock_(std::move(clock)),
      stream_(zeus::io::open_stream(config_.uri)),
      decoder_(config_.decoder),
      health_(config_.name, config_.expected_rate_hz) {
  if (config_.local_frame) local_frame_.emplace(*config_.local_frame);
  health_.set_detail("waiting for data on " + config_.uri);
}

GnssDriver::~GnssDriver() {
  stop();
}

bool GnssDriver::poll_once() {
  std::array<std::uint8_t, kReadChunk> buffer{};
  std::vector<GnssSample> batch;
  bool more = true;
  // Every decoded sample, from a read or from the end of the stream, goes through here (under
  // mutex_): into the batch, the health, and the local frame.
  const auto take = [&](std::int64_t now) {
    return [&, now](const GnssSample& s) {
      batch.push_back(s);
      if (const auto* fix = std::get_if<GnssFix>(&s)) {
        if (fix->dimension >= 2) health_.on_sample(now);
        if (local_frame_ && fix->dimension >= 2 && std::isfinite(fix->lat_deg)) {
          const double alt = std::isfinite(fix->alt_hae_m)
                                 ? fix->alt_hae_m
                                 : local_frame_->config().origin_alt_hae_m;
          const Enu enu = local_frame_->to_enu(fix->lat_deg, fix->lon_deg, alt);
          GnssLocalPosition p;
          p.stamp_ns = fix->stamp_ns;
          p.utc_ns = fix->utc_ns;
          p.east_m = enu.east_m;
          p.north_m = enu.north_m;
          p.up_m = enu.up_m;
          p.covariance_enu_m2 = fix->covariance_enu_m2;
          p.type = fix->type;
          batch.emplace_back(p);
        }
      }
    };
  };
  for (std::size_t i = 0; i < kMaxReadsPerPoll; ++i) {
    zeus::io::ReadResult r;
    try {
      r = stream_->read(buffer);
    } catch (const zeus::io::IoError& e) {
      std::lock_guard lock(mutex_);
      ++transport_errors_;
      health_.set_detail(e.what());
      ended_ = true;
      more = false;
      break;
    }
    if (r.status == zeus::io::ReadStatus::kData) {
      const std::int64_t now = clock_();
      std::lock_guard lock(mutex_);
      decoder_.feed({buffer.data(), r.bytes}, now, take(now));
      const auto& stats = decoder_.stats();
      health_.set_counters(now, stats.error_total() + transport_errors_, queue_drops_);
      if (!stats.last_error.empty()) health_.set_detail(stats.last_error);
      continue;
    }
    if (r.status == zeus::io::ReadStatus::kEndOfStream) {
      std::lock_guard lock(mutex_);
      if (!ended_) {
        decoder_.finish(take(clock_()));  // the last epoch is published too
        health_.set_detail("end of stream on " + config_.uri);
      }
      ended_ = true;
      more = false;
    } else if (r.status == zeus::io::ReadStatus::kDisconnected) {
      std::lock_guard lock(mutex_);
      health_.set_detail("disconnected from " + config_.uri + ", reconnecting");
    }
    break;
  }
  dispatch(batch);
  return more;
}

void GnssDriver::dispatch(std::vector<GnssSample>& batch) {
  if (batch.empty()) return;
  if (callback_) {
    for (const auto& s : batch) callback_(s);
    return;
  }
  std::lock_guard lock(mutex_);
  for (const auto& s : batch) {
    if (queue_.size() >= config_.queue_capacity) {
      queue_.pop_front();  // newest data matters most to a car
      ++queue_drops_;
    }
    queue_.push_back(s);
  }
  health_.set_counters(clock_(), decoder_.stats().error_total() + transport_errors_, queue_drops_);
}

std::vector<GnssSample> GnssDriver::drain() {
  std::lock_guard lock(mutex_);
  std::vector<GnssSample> out(std::make_move_iterator(queue_.begin()),
                              std::make_move_iterator(queue_.end()));
  queue_.clear();
  return out;
}

zeus::hal::DriverHealth GnssDriver::health(std::int64_t now_ns) const {
  std::lock_guard lock(mutex_);
  auto h = health_.snapshot(now_ns);
  if (ended_) h.status = zeus::hal::HealthStatus::kDead;  // finite input over: nothing will come
  return h;
}

DecoderStats GnssDriver::decoder_stats() const {
  std::lock_guard lock(mutex_);
  return decoder_.stats();
}

void GnssDriver::start() {
  if (running_.exchange(true)) return;
  wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  thread_ = std::thread([this] { run(); });
}

void GnssDriver::stop() {
  if (!running_.exchange(false)) return;
  const std::uint64_t one = 1;
  if (wake_fd_ >= 0) (void)::write(wake_fd_, &one, sizeof one);
  if (thread_.joinable()) thread_.join();
  if (wake_fd_ >= 0) ::close(wake_fd_);
  wake_fd_ = -1;
}

void GnssDriver::run() {
  while (running_.load()) {
    pollfd fds[2] = {{stream_->fd(), POLLIN, 0}, {wake_fd_, POLLIN, 0}};
    // The timeout bounds how long a hang inside the kernel could go unnoticed; health is
    // computed from time, not from this loop, so a stuck loop still reads as stale.
    const int n = ::poll(fds, 2, 100);
    if (n < 0) continue;
    if (fds[1].revents & POLLIN) break;
    if (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) {
      if (!poll_once()) {
        // Finite input finished: nothing more will come, idle until stopped.
        pollfd wake{wake_fd_, POLLIN, 0};
        ::poll(&wake, 1, -1);
        break;
      }
    }
  }
}

}  // namespace zeus::gnss
