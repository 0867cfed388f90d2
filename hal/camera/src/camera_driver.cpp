#include "zeus/camera/camera_driver.hpp"

#include <utility>

namespace zeus::camera {
namespace {

using Loop = hal::ReadingLoop<Frame>;

// The camera's part of the reading loop: one frame per read, stamped when it was read.
class CameraReader final : public Loop::Reader {
 public:
  explicit CameraReader(CameraDriverConfig config) : config_(std::move(config)) {}

  void open(Loop::Context&) override { source_ = open_frame_source(config_.camera); }

  hal::ReadStep read(Loop::Context& loop) override {
    bool got = false;
    try {
      got = source_->read(image_);
    } catch (const std::exception& e) {
      loop.error(e.what());
    }
    if (!got) {
      if (source_->finished() && !config_.reopen_finished) return hal::ReadStep::kFinished;
      if (!source_->finished()) {
        loop.error("camera URI '" + config_.camera.uri + "': read failed, reopening");
      }
      return hal::ReadStep::kRetry;
    }
    Frame frame;
    frame.stamp_ns = loop.now();
    frame.sequence = sequence_;
    try {
      finish_frame(config_.camera, image_, frame);
    } catch (const std::exception& e) {
      loop.error(e.what());
      return hal::ReadStep::kContinue;
    }
    // The camera's JPEG still shows this frame only if it was not resized.
    std::vector<std::uint8_t> jpeg = source_->take_jpeg();
    if (frame.image.size() == image_.size()) frame.source_jpeg = std::move(jpeg);
    ++sequence_;
    const std::int64_t stamp_ns = frame.stamp_ns;
    loop.deliver(std::move(frame), stamp_ns);
    return hal::ReadStep::kContinue;
  }

  void close() override { source_.reset(); }

 private:
  const CameraDriverConfig config_;
  std::unique_ptr<FrameSource> source_;
  cv::Mat image_;
  std::uint64_t sequence_ = 0;  // frames delivered since start()
};

hal::ReadingLoopConfig loop_config(const CameraDriverConfig& config) {
  hal::ReadingLoopConfig c;
  c.name = config.camera.name;
  c.expected_rate_hz = config.expected_rate_hz;
  c.queue_depth = config.queue_depth;
  c.reopen_backoff_ms = config.reopen_backoff_ms;
  c.hung_after_ms = config.hung_after_ms;
  c.thread = "capture thread";
  c.sample = "frame";
  return c;
}

}  // namespace

CameraDriver::CameraDriver(const CameraDriverConfig& config, FrameCallback on_frame)
    : Loop(
          loop_config(config),
          [config](Loop::Context&) { return std::make_unique<CameraReader>(config); },
          std::move(on_frame)) {}

}  // namespace zeus::camera
