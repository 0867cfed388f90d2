// zeusd's compressed camera topic carries the camera's own JPEG, byte for byte, when the camera
// sends JPEG (MJPEG over HTTP) and the frame keeps its size: no decode-encode round trip and no
// second loss of quality. A configured jpeg_quality, or a size the camera does not send,
// re-encodes. The camera simulator's frames are reproducible (frame N is render_frame(N) at the
// simulator's quality), so the test knows the bytes the camera sent.
#include <gtest/gtest.h>
#include <sys/socket.h>

#include <chrono>
#include <map>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <thread>
#include <vector>

#include "support/bench.hpp"
#include "support/ports.hpp"
#include "zeus/client/client.hpp"
#include "zeus/sim_camera/synthetic_scene.hpp"

namespace zeus::itest {
namespace {

using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;

constexpr int kWidth = 320, kHeight = 240, kCameraQuality = 60;
constexpr double kRateHz = 10.0;

std::string missing() {
  std::string m = Bench::missing_binaries();
  if (binary("zeus-camera-sim").empty())
    m += std::string(m.empty() ? "" : ", ") + "zeus-camera-sim";
  return m;
}

// The bytes the camera simulator sent for the frame this JPEG shows.
Bytes camera_bytes(const cv::Mat& decoded) {
  const auto index = sim_camera::read_counter(decoded);
  Bytes jpeg;
  cv::imencode(".jpg", sim_camera::render_frame(index, kWidth, kHeight, kRateHz), jpeg,
               {cv::IMWRITE_JPEG_QUALITY, kCameraQuality});
  return jpeg;
}

struct Received {
  std::mutex mutex;
  std::map<std::string, std::vector<Bytes>> jpegs;  // by driver name
  std::size_t count(const std::string& name) {
    std::lock_guard lock(mutex);
    return jpegs[name].size();
  }
};

TEST(ZeusdCameraJpeg, TheCamerasOwnJpegGoesOutUnlessAQualityOrAnotherSizeIsAsked) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  const std::string port = std::to_string(free_loopback_port(SOCK_STREAM));
  const std::string uri = "mjpeg:http://127.0.0.1:" + port + "/stream.mjpg";
  BenchOptions options;
  const std::string common = ", kind: camera, uri: \"" + uri +
                             "\", expected_rate_hz: 10, raw: false, jpeg: true, reaction: warn";
  options.extra_yaml =
      "drivers:\n"
      "  - {name: own" +
      common +
      "}\n"
      "  - {name: requality" +
      common +
      ", jpeg_quality: 90}\n"
      "  - {name: resized" +
      common + ", width: 160, height: 120}\n";
  Bench bench("camera-jpeg", options);
  ChildProcess camera({binary("zeus-camera-sim").string(), "--port", port, "--width",
                       std::to_string(kWidth), "--height", std::to_string(kHeight), "--rate", "10",
                       "--quality", std::to_string(kCameraQuality)},
                      bench.dir() / "camera-sim.log");

  Received r;
  client::ClientConfig config;
  config.name = "jpeg-subscriber";
  config.dds.domain_id = bench.domain();
  client::Client car(config);
  std::vector<std::unique_ptr<client::Stream<interface::CompressedImage>>> streams;
  for (const std::string name : {"own", "requality", "resized"}) {
    streams.push_back(car.compressed_image(name, [&r, name](const interface::CompressedImage& i) {
      std::lock_guard lock(r.mutex);
      r.jpegs[name].emplace_back(i.data._buffer, i.data._buffer + i.data._length);
    }));
  }
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < until &&
         (r.count("own") < 5 || r.count("requality") < 5 || r.count("resized") < 5)) {
    std::this_thread::sleep_for(50ms);
  }
  std::lock_guard lock(r.mutex);
  ASSERT_GE(r.jpegs["own"].size(), 5u) << bench.zeusd().log() << camera.log();
  ASSERT_GE(r.jpegs["requality"].size(), 5u) << bench.zeusd().log();
  ASSERT_GE(r.jpegs["resized"].size(), 5u) << bench.zeusd().log();

  for (const Bytes& jpeg : r.jpegs["own"]) {
    const cv::Mat decoded = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    ASSERT_FALSE(decoded.empty());
    EXPECT_TRUE(jpeg == camera_bytes(decoded)) << "not the camera's bytes (" << jpeg.size() << ")";
  }
  for (const Bytes& jpeg : r.jpegs["requality"]) {
    const cv::Mat decoded = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    ASSERT_EQ(decoded.size(), cv::Size(kWidth, kHeight));
    // Encoded again at 90: a larger file than the camera's at 60, of the same picture.
    EXPECT_GT(jpeg.size(), camera_bytes(decoded).size());
  }
  for (const Bytes& jpeg : r.jpegs["resized"]) {
    EXPECT_EQ(cv::imdecode(jpeg, cv::IMREAD_COLOR).size(), cv::Size(160, 120));
  }
}

}  // namespace
}  // namespace zeus::itest
