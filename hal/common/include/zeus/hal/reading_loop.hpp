// The reading thread of every threaded driver (LIDAR, camera), as one piece: the device is
// opened on the thread and reopened when a read fails (after a backoff) or when the driver asks
// (a silent source); samples go to a BoundedQueue (oldest dropped, counted) and an optional
// callback; a one-second window gives the measured rate; a heartbeat and
// judge_reading_thread() give the health. A driver supplies only its Reader: open the device
// and one bounded read step. All state is shared with the thread, so a thread stuck in a read
// can be detached by stop() and outlive its owner safely.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "zeus/hal/abandonable_thread.hpp"
#include "zeus/hal/bounded_queue.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/hal/health.hpp"

namespace zeus::hal {

struct ReadingLoopConfig {
  std::string name;  // health name: "lidar", "camera_front"
  double expected_rate_hz = 0.0;
  std::size_t queue_depth = 1;
  int reopen_backoff_ms = 500;  // wait after a failed open or read before opening again
  int hung_after_ms = 1000;     // heartbeat older than this = dead (a read blocked)
  // How health details name the thread and a sample: "capture thread unresponsive ...",
  // "frame callback threw: ...".
  std::string thread = "reading thread";
  std::string sample = "sample";
  std::function<std::int64_t()> monotonic_ns;  // time is an input; empty = hal::monotonic_ns
};

// What a Reader's read step asks the loop to do next.
enum class ReadStep : std::uint8_t {
  kContinue,  // read or waited its bounded time: read again
  kReopen,    // close the device and open it again at once (it went silent)
  kRetry,     // close it and open it again after the backoff (it failed or ran dry)
  kFinished,  // a finite source ended: the thread ends, health reports it finished
};

template <class Sample>
class ReadingLoop {
 public:
  using SamplePtr = std::shared_ptr<const Sample>;
  using Callback = std::function<void(const SamplePtr&)>;  // runs on the reading thread

  // The loop as its Reader sees it, on the reading thread.
  class Context {
   public:
    std::int64_t now() const {
      return config.monotonic_ns ? config.monotonic_ns() : monotonic_ns();
    }
    bool stopping() const { return stop; }

    // One error (counted in health), `why` becoming the detail.
    void error(std::string why) {
      std::lock_guard lock(mutex);
      ++errors;
      detail = std::move(why);
    }
    // The detail alone, not an error (a silent source being reopened).
    void note(std::string why) {
      std::lock_guard lock(mutex);
      detail = std::move(why);
    }
    // Counts the device keeps itself (a decoder's rejected packets, packets known lost), added
    // to health's errors and drops.
    void set_device_counts(std::uint64_t errors_total, std::uint64_t drops_total) {
      std::lock_guard lock(mutex);
      device_errors = errors_total;
      device_drops = drops_total;
    }
    // Hands a sample on: queue, rate window, callback. `lost` = data known lost making it (a
    // revolution's missing packets), which makes health degraded while in the window.
    void deliver(Sample&& sample, std::int64_t stamp_ns, std::uint32_t lost = 0) {
      auto shared = std::make_shared<const Sample>(std::move(sample));
      {
        std::lock_guard lock(mutex);
        last_sample_ns = stamp_ns;
        ++samples;
        recent.emplace_back(stamp_ns, lost);
        while (!recent.empty() && recent.front().first < stamp_ns - kWindowNs) recent.pop_front();
      }
      queue->push(shared);
      if (!on_sample) return;
      try {
        on_sample(shared);
      } catch (const std::exception& e) {
        error(config.sample + " callback threw: " + e.what());
      }
    }

   private:
    friend class ReadingLoop;
    static constexpr std::int64_t kWindowNs = 1'000'000'000;

    void beat() { heartbeat_ns = now(); }
    void pause(int ms) {  // sleeps up to ms, waking early on stop
      for (int slept = 0; slept < ms && !stop; slept += 20)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }

    ReadingLoopConfig config;
    Callback on_sample;
    std::atomic<bool> stop{false}, running{false}, finished{false};
    std::atomic<std::int64_t> heartbeat_ns{0}, started_ns{0};
    std::atomic<std::uint64_t> reopens{0};
    AbandonableThread thread;
    std::optional<BoundedQueue<SamplePtr>> queue;  // sized from config in the constructor

    mutable std::mutex mutex;                                   // guards everything below
    std::deque<std::pair<std::int64_t, std::uint32_t>> recent;  // (stamp ns, lost) in the window
    std::int64_t last_sample_ns = 0;
    std::uint64_t samples = 0, errors = 0, device_errors = 0, device_drops = 0;
    std::string detail;
  };

  // The device side a driver supplies; made on the reading thread at each start().
  class Reader {
   public:
    virtual ~Reader() = default;
    // Opens the device; a throw is counted as an error and the open retried after the backoff.
    virtual void open(Context& loop) = 0;
    // Waits a bounded time for data and delivers what it makes. A throw is counted as an
    // error and the device reopened after the backoff.
    virtual ReadStep read(Context& loop) = 0;
    virtual void close() = 0;
  };
  using ReaderFactory = std::function<std::unique_ptr<Reader>(Context& loop)>;

  ReadingLoop(const ReadingLoopConfig& config, ReaderFactory make_reader, Callback on_sample = {})
      : state_(std::make_shared<Context>()), make_reader_(std::move(make_reader)) {
    state_->config = config;
    state_->on_sample = std::move(on_sample);
    state_->queue.emplace(state_->config.queue_depth);
  }
  ~ReadingLoop() { stop(); }
  ReadingLoop(const ReadingLoop&) = delete;
  ReadingLoop& operator=(const ReadingLoop&) = delete;

  void start() {
    Context& s = *state_;
    if (s.running) return;
    s.stop = false;
    s.finished = false;
    s.queue->restart();
    s.running = true;
    s.beat();
    s.started_ns = s.heartbeat_ns.load();
    s.thread.start([state = state_, make_reader = make_reader_] {
      try {
        run(*state, make_reader);
      } catch (const std::exception& e) {
        state->error(state->config.thread + " stopped: " + e.what());
      }
      state->running = false;
    });
  }

  // Asks the thread to finish and waits up to `timeout`; a thread that does not (stuck in a
  // read or a callback) is detached and reported dead.
  void stop(std::chrono::milliseconds timeout = std::chrono::milliseconds(2000)) {
    Context& s = *state_;
    if (!s.thread.joinable()) return;
    s.stop = true;
    if (!s.thread.finish(timeout)) {
      s.note(s.config.thread + " did not stop within " + std::to_string(timeout.count()) +
             " ms; detached");
    }
    s.running = false;
  }

  // Oldest queued sample, waiting up to `timeout`; nullptr if none.
  SamplePtr pop(std::chrono::milliseconds timeout = std::chrono::milliseconds(0)) {
    return state_->queue->pop(timeout).value_or(nullptr);
  }
  bool finished() const { return state_->finished; }
  std::uint64_t reopens() const { return state_->reopens; }
  std::int64_t now() const { return state_->now(); }

  DriverHealth health() const { return health(now()); }
  DriverHealth health(std::int64_t now_ns) const {
    const Context& s = *state_;
    DriverHealth h;
    h.name = s.config.name;
    h.expected_rate_hz = s.config.expected_rate_hz;
    std::size_t in_window = 0;
    std::uint64_t lost_in_window = 0;
    {
      std::lock_guard lock(s.mutex);
      h.last_sample_ns = s.last_sample_ns;
      h.samples = s.samples;
      h.errors = s.errors + s.device_errors;
      h.drops = s.device_drops + s.queue->drops();
      h.detail = s.detail;
      for (const auto& [stamp, lost] : s.recent) {
        if (stamp >= now_ns - Context::kWindowNs && stamp <= now_ns) {
          ++in_window;
          lost_in_window += lost;
        }
      }
    }
    h.measured_rate_hz = static_cast<double>(in_window);
    const std::string hung = s.config.thread + " unresponsive (blocked in a read)";
    judge_reading_thread(h,
                         {s.running, s.finished, s.started_ns, s.heartbeat_ns,
                          std::int64_t{s.config.hung_after_ms} * 1'000'000, hung.c_str()},
                         now_ns, /*lossy=*/lost_in_window > 0);
    return h;
  }

 private:
  static void run(Context& s, const ReaderFactory& make_reader) {
    const std::unique_ptr<Reader> reader = make_reader(s);
    bool open = false;
    while (!s.stop) {
      s.beat();
      if (!open) {
        try {
          reader->open(s);
          open = true;
        } catch (const std::exception& e) {
          s.error(e.what());
          s.pause(s.config.reopen_backoff_ms);
          continue;
        }
      }
      ReadStep step = ReadStep::kRetry;
      try {
        step = reader->read(s);
      } catch (const std::exception& e) {
        s.error(e.what());
      }
      s.beat();
      if (step == ReadStep::kContinue) continue;
      if (step == ReadStep::kFinished) {
        s.finished = true;
        s.queue->finish();  // wakes a consumer waiting in pop()
        break;
      }
      reader->close();
      open = false;
      ++s.reopens;
      if (step == ReadStep::kRetry) s.pause(s.config.reopen_backoff_ms);
    }
  }

  std::shared_ptr<Context> state_;
  ReaderFactory make_reader_;
};

}  // namespace zeus::hal
