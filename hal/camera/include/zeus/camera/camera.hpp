// Camera capture through OpenCV, picked by a URI:
//   v4l2:/dev/video0                      V4L2 device (OpenCV CAP_V4L2)
//   gst:videotestsrc ! videoconvert ! appsink   GStreamer pipeline ending in appsink
//   file:/path/video.mp4[?loop=1]          video file (FFmpeg), paced at its own frame rate
//   folder:/path/images?rate=10[&loop=1]   image files in name order, at `rate` frames/s
//   mjpeg:http://HOST:PORT/PATH            MJPEG over HTTP (IP cameras), read natively
//   http://..., https://..., rtsp://...    network stream through FFmpeg (RTSP, HLS, ...)
// Resolution, rate and pixel format (FOURCC) are requested from the device; frames that come
// back at another size are resized so consumers always get what was configured.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "zeus/hal/config_error.hpp"
#include "zeus/hal/uri.hpp"

namespace zeus::camera {

class CameraError : public hal::ConfigError {
 public:
  using hal::ConfigError::ConfigError;
};

struct CameraConfig {
  std::string name = "camera";
  std::string uri;
  int width = 0;  // 0 = the device's default
  int height = 0;
  double rate_hz = 0;        // requested from the device (and the folder/file pace); 0 = default
  std::string pixel_format;  // FOURCC asked of V4L2, e.g. "MJPG", "YUYV"; empty = default
  bool jpeg = false;         // also JPEG-encode each frame (for streaming)
  int jpeg_quality = 85;
};

struct Frame {
  cv::Mat image;                   // BGR 8-bit
  std::int64_t stamp_ns = 0;       // monotonic (CLOCK_MONOTONIC) time the frame was read
  std::uint64_t sequence = 0;      // frames delivered by this driver, from 0
  std::vector<std::uint8_t> jpeg;  // when CameraConfig::jpeg
  // The camera's own JPEG of this frame, byte for byte, when the source received one (MJPEG
  // over HTTP) and the frame kept its size; empty otherwise. Whoever publishes JPEG can send it
  // on instead of encoding the decoded image again.
  std::vector<std::uint8_t> source_jpeg;
};

// One opened capture. read() returns false when no frame came (end of a replay, a device
// error); the driver then reopens it.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual bool read(cv::Mat& out) = 0;
  // The JPEG the last read() decoded, for sources that receive JPEG; empty for the others.
  virtual std::vector<std::uint8_t> take_jpeg() { return {}; }
  virtual bool finished() const { return false; }  // a non-looping file/folder reached its end
};

// Checks the scheme and splits the options of file: and folder: (the other schemes' rest is
// handed on whole); throws CameraError ("camera URI '<text>': ...").
hal::Uri parse_camera_uri(std::string_view text);
// Throws CameraError naming the URI (unknown scheme, bad option, device that will not open).
std::unique_ptr<FrameSource> open_frame_source(const CameraConfig& config);

// Applies the configured size; encodes JPEG when asked. Throws CameraError on an empty image.
void finish_frame(const CameraConfig& config, cv::Mat image, Frame& out);

}  // namespace zeus::camera
