// Camera sources on real files: an image folder (also written live), a video file, JPEG output,
// bad URIs; the synthetic scene's counter survives JPEG.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "zeus/camera/camera_driver.hpp"
#include "zeus/sim_camera/synthetic_scene.hpp"
#include "zeus/testing/error_of.hpp"
#include "zeus/testing/uri_forms.hpp"

namespace zeus::camera {
namespace {

using namespace std::chrono_literals;

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    char name[] = "/tmp/zeus_camera_XXXXXX";
    path = ::mkdtemp(name);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
};

std::string error_of(const CameraConfig& config) {
  return testing::error_of<CameraError>([&] { open_frame_source(config); }, "");
}

TEST(Camera, SyntheticCounterSurvivesJpeg) {
  for (std::uint64_t i : {0ull, 1ull, 77ull, 40000ull}) {
    std::vector<std::uint8_t> jpeg;
    cv::imencode(".jpg", sim_camera::render_frame(i, 320, 240, 20), jpeg,
                 {cv::IMWRITE_JPEG_QUALITY, 60});
    EXPECT_EQ(sim_camera::read_counter(cv::imdecode(jpeg, cv::IMREAD_COLOR)), i);
  }
}

TEST(Camera, BadUrisNameTheProblem) {
  CameraConfig c;
  c.uri = "nonsense";
  EXPECT_NE(error_of(c).find("camera URI 'nonsense': no scheme"), std::string::npos);
  c.uri = "ftp://x";
  EXPECT_NE(error_of(c).find("unknown scheme 'ftp'"), std::string::npos);
  c.uri = "folder:/nonexistent?rate=5";
  EXPECT_NE(error_of(c).find("not a directory"), std::string::npos);
  TempDir dir;
  c.uri = "folder:" + dir.path.string() + "?rate=abc";
  EXPECT_NE(error_of(c).find("option rate=abc"), std::string::npos);
  c.uri = "file:/nonexistent.mp4";
  EXPECT_NE(error_of(c).find("no such file"), std::string::npos);
  c.uri = "v4l2:/dev/video99";
  c.pixel_format = "MJPEG";
  EXPECT_NE(error_of(c).find("FOURCC"), std::string::npos);
}

// Every form camera.hpp and docs/camera.md show: file: and folder: take options, the others'
// rest is handed to the backend whole (a pipeline or URL may hold '?' of its own).
TEST(Camera, EveryDocumentedUriFormParses) {
  zeus::testing::expect_uri_forms(
      {
          {"v4l2:/dev/video0", "v4l2", "/dev/video0", 0},
          {"gst:videotestsrc ! videoconvert ! appsink", "gst",
           "videotestsrc ! videoconvert ! appsink", 0},
          {"file:/path/video.mp4", "file", "/path/video.mp4", 0},
          {"file:/path/video.mp4?loop=1", "file", "/path/video.mp4", 1},
          {"folder:/path/images?rate=10", "folder", "/path/images", 1},
          {"folder:/path/images?rate=10&loop=1", "folder", "/path/images", 2},
          {"mjpeg:http://127.0.0.1:8090/stream.mjpg", "mjpeg", "http://127.0.0.1:8090/stream.mjpg",
           0},
          {"mjpeg:http://cam/video.cgi?res=hd", "mjpeg", "http://cam/video.cgi?res=hd", 0},
          {"http://cam/stream?x=1", "http", "//cam/stream?x=1", 0},
          {"https://cam/stream", "https", "//cam/stream", 0},
          {"rtsp://cam:554/live", "rtsp", "//cam:554/live", 0},
      },
      [](const char* text) { return parse_camera_uri(text); });
}

TEST(Camera, FolderReplaysInOrderAtItsRateResizedAndJpegEncoded) {
  TempDir dir;
  for (int i = 0; i < 6; ++i)
    cv::imwrite((dir.path / ("img_" + std::to_string(100 + i) + ".png")).string(),
                sim_camera::render_frame(static_cast<std::uint64_t>(i), 320, 240, 10));
  CameraDriverConfig config;
  config.camera.uri = "folder:" + dir.path.string() + "?rate=20";
  config.camera.width = 640;
  config.camera.height = 480;
  config.camera.jpeg = true;
  config.expected_rate_hz = 20;
  config.queue_depth = 16;
  CameraDriver driver(config);
  const auto start = std::chrono::steady_clock::now();
  driver.start();
  std::vector<FramePtr> frames;
  while (frames.size() < 6 && std::chrono::steady_clock::now() - start < 5s)
    if (FramePtr f = driver.pop(100ms)) frames.push_back(f);
  ASSERT_EQ(frames.size(), 6u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i]->sequence, i);
    EXPECT_EQ(frames[i]->image.cols, 640);
    EXPECT_EQ(frames[i]->image.rows, 480);
    const cv::Mat decoded = cv::imdecode(frames[i]->jpeg, cv::IMREAD_COLOR);
    ASSERT_FALSE(decoded.empty());
    cv::Mat small;
    cv::resize(decoded, small, {320, 240}, 0, 0, cv::INTER_AREA);
    EXPECT_EQ(sim_camera::read_counter(small), i);
    if (i > 0) {
      EXPECT_GT(frames[i]->stamp_ns, frames[i - 1]->stamp_ns);
    }
  }
  // Paced at 20 Hz on an absolute schedule: 5 intervals take about 250 ms.
  EXPECT_GT(frames.back()->stamp_ns - frames.front()->stamp_ns, 200'000'000);
  ASSERT_TRUE([&] {
    for (int i = 0; i < 100 && !driver.finished(); ++i) std::this_thread::sleep_for(20ms);
    return driver.finished();
  }());
  EXPECT_EQ(driver.health().status, hal::HealthStatus::kDead);
  EXPECT_EQ(driver.health().samples, 6u);
}

TEST(Camera, VideoFileIsDecodedFrameByFrame) {
  TempDir dir;
  const std::string path = (dir.path / "clip.avi").string();
  {
    cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, {320, 240});
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < 10; ++i)
      writer.write(sim_camera::render_frame(static_cast<std::uint64_t>(i), 320, 240, 25));
  }
  CameraConfig config;
  config.uri = "file:" + path;
  config.rate_hz = 200;  // replay faster than the file's 25 Hz
  auto source = open_frame_source(config);
  cv::Mat image;
  int frames = 0;
  while (source->read(image)) {
    EXPECT_EQ(sim_camera::read_counter(image), frames);
    ++frames;
  }
  EXPECT_EQ(frames, 10);
  EXPECT_TRUE(source->finished());
}

}  // namespace
}  // namespace zeus::camera
