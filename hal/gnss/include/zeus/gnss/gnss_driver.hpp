// The GNSS driver zeusd runs: a transport from a URI (hal/io), the decoder, the local frame
// and health. Run it on its own thread (start/stop) or from an epoll loop (fd + poll_once).
// Samples go to the callback (on the reading thread, no lock held) or, without one, to a
// bounded queue read with drain(); overflow is counted as drops. Bad input never throws.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "zeus/gnss/decoder.hpp"
#include "zeus/gnss/health_tracker.hpp"
#include "zeus/gnss/local_frame.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/hal/health.hpp"
#include "zeus/io/byte_stream.hpp"

namespace zeus::gnss {

struct GnssDriverConfig {
  std::string uri;  // tcp:127.0.0.1:5017, serial:/dev/ttyUSB0?baud=115200, ...
  std::string name = "gnss";
  double expected_rate_hz = 10.0;  // of fixes; the stale limit is twice this period
  DecoderOptions decoder;
  std::optional<LocalFrameConfig> local_frame;
  std::size_t queue_capacity = 4096;
};

class GnssDriver {
 public:
  using Callback = std::function<void(const GnssSample&)>;
  using Clock = std::function<std::int64_t()>;  // monotonic ns

  // Opens the transport; throws zeus::io::IoError naming the URI, or std::invalid_argument
  // for a bad local frame.
  explicit GnssDriver(GnssDriverConfig config, Callback callback = {},
                      Clock clock = &zeus::hal::monotonic_ns);
  ~GnssDriver();
  GnssDriver(const GnssDriver&) = delete;
  GnssDriver& operator=(const GnssDriver&) = delete;

  int fd() const { return stream_->fd(); }
  // Reads what is available now and decodes it. False once a finite input (file) has ended.
  bool poll_once();
  void start();  // reading thread
  void stop();   // joins it; safe to call twice

  std::vector<GnssSample> drain();
  zeus::hal::DriverHealth health() const { return health(clock_()); }
  zeus::hal::DriverHealth health(std::int64_t now_ns) const;
  DecoderStats decoder_stats() const;
  const GnssDriverConfig& config() const { return config_; }

 private:
  void run();
  void dispatch(std::vector<GnssSample>& batch);

  GnssDriverConfig config_;
  Callback callback_;
  Clock clock_;
  std::unique_ptr<zeus::io::ByteStream> stream_;
  std::optional<LocalFrame> local_frame_;

  mutable std::mutex mutex_;  // guards everything below
  GnssDecoder decoder_;
  HealthTracker health_;
  std::deque<GnssSample> queue_;
  std::uint64_t queue_drops_ = 0;
  std::uint64_t transport_errors_ = 0;
  bool ended_ = false;

  std::atomic<bool> running_{false};
  int wake_fd_ = -1;  // eventfd that interrupts the reading thread's poll
  std::thread thread_;
};

}  // namespace zeus::gnss
