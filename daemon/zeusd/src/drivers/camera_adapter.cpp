// Camera -> rt/.../image_raw and/or image_raw/compressed. The capture thread lives in the hal
// driver (OpenCV reads block); the worker pops frames, converts and publishes them, each topic
// only while a reader is matched. The JPEG is the camera's own when it sent one at the
// configured size and no jpeg_quality is set; otherwise the worker encodes it.
#include <opencv2/imgcodecs.hpp>

#include "zeus/camera/camera_driver.hpp"
#include "zeus/daemon/sensor_hub.hpp"
#include "zeus/daemon/sensor_messages.hpp"
#include "zeus/link/daemon_link.hpp"

namespace zeus::daemon {
namespace {

constexpr int kDefaultJpegQuality = 85;  // when zeusd encodes and no jpeg_quality is set

camera::CameraDriverConfig driver_config(const DriverConfig& config) {
  camera::CameraDriverConfig c;
  c.camera.name = config.name;
  c.camera.uri = config.uri;
  c.camera.width = config.camera.width;
  c.camera.height = config.camera.height;
  c.camera.rate_hz = config.camera.rate_hz;
  c.camera.pixel_format = config.camera.pixel_format;
  // The adapter encodes the JPEG itself, and only while someone reads the compressed topic
  // (encoding a 1280x720 frame at 15 Hz cost more than decoding it).
  c.camera.jpeg = false;
  c.expected_rate_hz = config.expected_rate_hz;
  c.reopen_finished = true;  // a camera that ends is a camera to reopen
  return c;
}

class CameraAdapter final : public Driver {
 public:
  CameraAdapter(const DriverConfig& config, link::DaemonLink* link)
      : config_(config), link_(link), driver_(driver_config(config)) {
    driver_.start();
  }
  ~CameraAdapter() override { driver_.stop(); }

  const std::string& name() const override { return config_.name; }

  void poll(std::chrono::milliseconds timeout) override {
    const camera::FramePtr frame = driver_.pop(timeout);
    if (!frame || !link_) return;
    if (config_.camera.raw && link_->image_read(config_.name)) {
      link_->publish_image(config_.name,
                           to_image(*frame, config_.camera.encoding, config_.frame_id, scratch_));
    }
    if (config_.camera.jpeg && link_->compressed_image_read(config_.name)) {
      compressed_.stamp_ns = frame->stamp_ns;
      compressed_.sequence = frame->sequence;
      if (!frame->source_jpeg.empty() && !config_.camera.jpeg_quality) {
        compressed_.jpeg = frame->source_jpeg;  // the camera's own bytes: no second encoding
      } else {
        cv::imencode(
            ".jpg", frame->image, compressed_.jpeg,
            {cv::IMWRITE_JPEG_QUALITY, config_.camera.jpeg_quality.value_or(kDefaultJpegQuality)});
      }
      link_->publish_compressed_image(config_.name,
                                      to_compressed_image(compressed_, config_.frame_id));
    }
  }

  hal::DriverHealth health(std::int64_t now_ns) const override { return driver_.health(now_ns); }

 private:
  DriverConfig config_;
  link::DaemonLink* link_;
  camera::CameraDriver driver_;
  cv::Mat scratch_;
  camera::Frame compressed_;  // the stamp and the JPEG of the frame published last (no image)
};

}  // namespace

std::unique_ptr<Driver> make_camera_adapter(const DriverConfig& config, link::DaemonLink* link) {
  return std::make_unique<CameraAdapter>(config, link);
}

}  // namespace zeus::daemon
