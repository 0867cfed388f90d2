#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "mjpeg_http.hpp"
#include "zeus/camera/camera.hpp"
#include "zeus/hal/uri.hpp"

namespace zeus::camera {
namespace {

constexpr hal::UriScheme kSchemes[] = {
    {"v4l2", "v4l2:/dev/videoN", false},
    {"gst", "gst:PIPELINE", false},
    {"file", "file:PATH", true},
    {"folder", "folder:DIR", true},
    {"mjpeg", "mjpeg:http://HOST:PORT/PATH", false},
    {"http", "http://...", false},
    {"https", "https://...", false},
    {"rtsp", "rtsp://...", false},
};

double number_option(const hal::Uri& uri, const char* key, double fallback, double min,
                     double max) {
  const double value = uri.number(key).value_or(fallback);
  if (!(value >= min && value <= max)) {
    uri.fail(fmt::format("option {}={} is not in [{}, {}]", key, uri.string(key).value_or(""), min,
                         max));
  }
  return value;
}

// Paces reads to a rate with an absolute schedule (no drift from read time).
class Pacer {
 public:
  explicit Pacer(double rate_hz) : period_(rate_hz > 0 ? 1.0 / rate_hz : 0.0) {}
  void wait() {
    if (period_ <= 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (next_ == std::chrono::steady_clock::time_point{} || next_ < now - std::chrono::seconds(1))
      next_ = now;
    std::this_thread::sleep_until(next_);
    next_ += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(period_));
  }

 private:
  double period_;
  std::chrono::steady_clock::time_point next_{};
};

class FolderSource final : public FrameSource {
 public:
  FolderSource(const hal::Uri& uri, double rate_hz, bool loop)
      : uri_(uri.name()), dir_(uri.rest), pacer_(rate_hz), loop_(loop) {
    if (!std::filesystem::is_directory(dir_))
      throw CameraError(uri.problem(dir_.string() + " is not a directory"));
    rescan();
    if (files_.empty() && !loop_)
      throw CameraError(uri.problem("no .png/.jpg/.jpeg/.bmp/.ppm images in " + dir_.string()));
  }
  bool read(cv::Mat& out) override {
    // A folder written live (a recorder, a simulator) grows: rescan when we run out.
    if (next_ >= files_.size()) {
      rescan();
      if (next_ >= files_.size()) {
        if (!loop_ || files_.empty()) {
          done_ = !loop_;
          return false;
        }
        next_ = 0;
      }
    }
    pacer_.wait();
    out = cv::imread(files_[next_++].string(), cv::IMREAD_COLOR);
    if (out.empty()) throw CameraError(uri_ + ": cannot decode " + files_[next_ - 1].string());
    return true;
  }
  bool finished() const override { return done_; }

 private:
  void rescan() {
    std::vector<std::filesystem::path> found;
    for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
      std::string ext = entry.path().extension().string();
      for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".ppm")
        found.push_back(entry.path());
    }
    std::sort(found.begin(), found.end());
    files_ = std::move(found);
  }
  std::string uri_;  // the URI's name(), for errors while reading
  std::filesystem::path dir_;
  Pacer pacer_;
  bool loop_;
  std::vector<std::filesystem::path> files_;
  std::size_t next_ = 0;
  bool done_ = false;
};

class OpenCvSource final : public FrameSource {
 public:
  OpenCvSource(std::string uri, const cv::VideoCapture& capture, double pace_hz, bool loop,
               bool is_file)
      : uri_(std::move(uri)),
        capture_(capture),  // a shared handle: copying it is what moving would do
        pacer_(pace_hz),
        loop_(loop),
        is_file_(is_file) {}
  bool read(cv::Mat& out) override {
    pacer_.wait();
    if (capture_.read(out) && !out.empty()) return true;
    if (is_file_ && loop_ && capture_.set(cv::CAP_PROP_POS_FRAMES, 0) && capture_.read(out) &&
        !out.empty())
      return true;
    done_ = is_file_ && !loop_;
    return false;
  }
  bool finished() const override { return done_; }

 private:
  std::string uri_;
  cv::VideoCapture capture_;
  Pacer pacer_;
  bool loop_, is_file_;
  bool done_ = false;
};

// The scheme is one of kSchemes (parse_camera_uri checked it).
std::unique_ptr<FrameSource> open_parsed(const CameraConfig& config, const hal::Uri& uri) {
  if (uri.scheme == "mjpeg") return open_mjpeg_http(uri);
  if (uri.scheme == "folder") {
    const double rate =
        number_option(uri, "rate", config.rate_hz > 0 ? config.rate_hz : 10.0, 0.01, 1000.0);
    const bool loop = number_option(uri, "loop", 0, 0, 1) != 0;
    return std::make_unique<FolderSource>(uri, rate, loop);
  }
  cv::VideoCapture capture;
  double pace_hz = 0;
  bool loop = false, is_file = false;
  std::vector<int> params;
  const auto add_param = [&](int key, int value) {
    params.push_back(key);
    params.push_back(value);
  };
  if (config.width > 0) add_param(cv::CAP_PROP_FRAME_WIDTH, config.width);
  if (config.height > 0) add_param(cv::CAP_PROP_FRAME_HEIGHT, config.height);
  if (uri.scheme == "v4l2") {
    if (!config.pixel_format.empty()) {
      if (config.pixel_format.size() != 4)
        throw CameraError("camera '" + config.name + "': pixel_format '" + config.pixel_format +
                          "' is not a FOURCC (4 characters, e.g. MJPG)");
      const std::string& f = config.pixel_format;
      add_param(cv::CAP_PROP_FOURCC, cv::VideoWriter::fourcc(f[0], f[1], f[2], f[3]));
    }
    capture.open(uri.rest, cv::CAP_V4L2, params);
    if (capture.isOpened() && config.rate_hz > 0) capture.set(cv::CAP_PROP_FPS, config.rate_hz);
  } else if (uri.scheme == "gst") {
    capture.open(uri.rest, cv::CAP_GSTREAMER);
  } else if (uri.scheme == "file") {
    if (!std::filesystem::exists(uri.rest))
      throw CameraError(uri.problem("no such file " + uri.rest));
    loop = number_option(uri, "loop", 0, 0, 1) != 0;
    is_file = true;
    capture.open(uri.rest, cv::CAP_ANY);
    // A file replays at its own frame rate (or the configured one), not as fast as decoded.
    pace_hz = config.rate_hz > 0 ? config.rate_hz : capture.get(cv::CAP_PROP_FPS);
  } else {  // http, https, rtsp: the whole URI is FFmpeg's
    capture.open(uri.text, cv::CAP_FFMPEG);
  }
  if (!capture.isOpened()) throw CameraError(uri.problem("cannot open"));
  return std::make_unique<OpenCvSource>(uri.text, capture, pace_hz, loop, is_file);
}

}  // namespace

hal::Uri parse_camera_uri(std::string_view text) {
  try {
    return hal::parse_uri(text, {"camera", kSchemes});
  } catch (const hal::UriError& e) {
    throw CameraError(e.what());
  }
}

std::unique_ptr<FrameSource> open_frame_source(const CameraConfig& config) {
  const hal::Uri uri = parse_camera_uri(config.uri);
  try {
    return open_parsed(config, uri);
  } catch (const hal::UriError& e) {  // an option of the wrong type or range
    throw CameraError(e.what());
  }
}

void finish_frame(const CameraConfig& config, cv::Mat image, Frame& out) {
  if (image.empty()) throw CameraError("camera '" + config.name + "': empty frame");
  if (image.channels() == 1) cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
  if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
  if (config.width > 0 && config.height > 0 &&
      (image.cols != config.width || image.rows != config.height))
    cv::resize(image, image, cv::Size(config.width, config.height), 0, 0, cv::INTER_AREA);
  out.image = std::move(image);
  out.jpeg.clear();
  if (config.jpeg)
    cv::imencode(".jpg", out.image, out.jpeg, {cv::IMWRITE_JPEG_QUALITY, config.jpeg_quality});
}

}  // namespace zeus::camera
