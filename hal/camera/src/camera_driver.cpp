#include "zeus/camera/camera_driver.hpp"

#include <atomic>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include "zeus/hal/abandonable_thread.hpp"
#include "zeus/hal/bounded_queue.hpp"
#include "zeus/hal/clock.hpp"

namespace zeus::camera {

struct CameraDriver::State {
  CameraDriverConfig config;
  FrameCallback on_frame;
  std::atomic<bool> stop{false}, running{false}, finished{false};
  std::atomic<std::int64_t> heartbeat_ns{0}, started_ns{0};
  hal::AbandonableThread thread;

  std::optional<hal::BoundedQueue<FramePtr>> queue;  // sized from config in the constructor

  mutable std::mutex mutex;  // guards everything below
  std::deque<std::int64_t> recent;
  std::int64_t last_frame_ns = 0;
  std::uint64_t frames = 0, errors = 0;
  std::string detail;

  void fail(const std::string& why) {
    std::lock_guard lock(mutex);
    ++errors;
    detail = why;
  }
  void pause(int ms) {
    for (int slept = 0; slept < ms && !stop; slept += 20)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  void deliver(Frame&& frame) {
    auto shared = std::make_shared<const Frame>(std::move(frame));
    {
      std::lock_guard lock(mutex);
      last_frame_ns = shared->stamp_ns;
      ++frames;
      recent.push_back(shared->stamp_ns);
      while (!recent.empty() && recent.front() < shared->stamp_ns - 1'000'000'000)
        recent.pop_front();
    }
    queue->push(shared);
    if (on_frame) {
      try {
        on_frame(shared);
      } catch (const std::exception& e) {
        fail(std::string("frame callback threw: ") + e.what());
      }
    }
  }

  void run() {
    std::unique_ptr<FrameSource> source;
    std::uint64_t sequence = 0;
    cv::Mat image;
    while (!stop) {
      heartbeat_ns = hal::monotonic_ns();
      if (!source) {
        try {
          source = open_frame_source(config.camera);
        } catch (const std::exception& e) {
          fail(e.what());
          pause(config.reopen_backoff_ms);
          continue;
        }
      }
      bool got = false;
      try {
        got = source->read(image);
      } catch (const std::exception& e) {
        fail(e.what());
      }
      heartbeat_ns = hal::monotonic_ns();
      if (!got) {
        if (source->finished() && !config.reopen_finished) {
          finished = true;
          queue->finish();  // wakes a consumer waiting in pop()
          break;
        }
        if (!source->finished())
          fail("camera uri '" + config.camera.uri + "': read failed, reopening");
        source.reset();
        pause(config.reopen_backoff_ms);
        continue;
      }
      Frame frame;
      frame.stamp_ns = hal::monotonic_ns();
      frame.sequence = sequence;
      try {
        finish_frame(config.camera, image, frame);
      } catch (const std::exception& e) {
        fail(e.what());
        continue;
      }
      ++sequence;
      deliver(std::move(frame));
    }
  }
};

CameraDriver::CameraDriver(CameraDriverConfig config, FrameCallback on_frame)
    : state_(std::make_shared<State>()) {
  state_->config = std::move(config);
  state_->on_frame = std::move(on_frame);
  state_->queue.emplace(state_->config.queue_depth);
}

CameraDriver::~CameraDriver() {
  stop();
}

void CameraDriver::start() {
  if (state_->running) return;
  state_->stop = false;
  state_->finished = false;
  state_->queue->restart();
  state_->running = true;
  state_->heartbeat_ns = hal::monotonic_ns();
  state_->started_ns = state_->heartbeat_ns.load();
  std::shared_ptr<State> state = state_;
  state_->thread.start([state] {
    try {
      state->run();
    } catch (const std::exception& e) {
      state->fail(std::string("capture thread stopped: ") + e.what());
    }
    state->running = false;
  });
}

void CameraDriver::stop(std::chrono::milliseconds timeout) {
  if (!state_->thread.joinable()) return;
  state_->stop = true;
  if (!state_->thread.finish(timeout)) {
    std::lock_guard lock(state_->mutex);
    state_->detail = "capture thread stuck in a read; detached";
  }
  state_->running = false;
}

FramePtr CameraDriver::pop(std::chrono::milliseconds timeout) {
  return state_->queue->pop(timeout).value_or(nullptr);
}

bool CameraDriver::finished() const {
  return state_->finished;
}
hal::DriverHealth CameraDriver::health() const {
  return health(hal::monotonic_ns());
}

hal::DriverHealth CameraDriver::health(std::int64_t now_ns) const {
  const State& s = *state_;
  hal::DriverHealth h;
  h.name = s.config.camera.name;
  h.expected_rate_hz = s.config.expected_rate_hz;
  std::size_t recent = 0;
  {
    std::lock_guard lock(s.mutex);
    h.last_sample_ns = s.last_frame_ns;
    h.samples = s.frames;
    h.errors = s.errors;
    h.drops = s.queue->drops();
    h.detail = s.detail;
    for (std::int64_t t : s.recent)
      if (t >= now_ns - 1'000'000'000 && t <= now_ns) ++recent;
  }
  h.measured_rate_hz = static_cast<double>(recent);
  hal::judge_reading_thread(h,
                            {s.running, s.finished, s.started_ns, s.heartbeat_ns,
                             std::int64_t{s.config.hung_after_ms} * 1'000'000,
                             "capture thread unresponsive (read blocked)"},
                            now_ns);
  return h;
}

}  // namespace zeus::camera
