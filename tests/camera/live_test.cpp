// Live: the camera driver reads zeus-camera-sim's MJPEG-over-HTTP stream on loopback; frames
// advance; stopping the device raises the health fault within 2x the frame period.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <thread>

#include "zeus/camera/camera_driver.hpp"
#include "zeus/sim_camera/synthetic_scene.hpp"

extern char** environ;

namespace zeus::camera {
namespace {

using namespace std::chrono_literals;

const std::filesystem::path kSim =
    std::filesystem::path(ZEUS_BINARY_DIR) / "bin" / "zeus-camera-sim";

std::uint16_t free_tcp_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

TEST(CameraLive, DriverReadsSimulatedMjpegStreamAndFaultsWhenItStops) {
  ASSERT_TRUE(std::filesystem::exists(kSim)) << kSim;
  const std::uint16_t port = free_tcp_port();
  std::vector<std::string> args = {kSim.string(), "--port", std::to_string(port),
                                   "--width",     "320",    "--height",
                                   "240",         "--rate", "20"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  std::this_thread::sleep_for(200ms);  // listening

  CameraDriverConfig config;
  config.camera.name = "camera_front";
  config.camera.uri = "mjpeg:http://127.0.0.1:" + std::to_string(port) + "/stream.mjpg";
  config.expected_rate_hz = 20;
  config.queue_depth = 64;
  config.reopen_backoff_ms = 200;
  CameraDriver driver(config);
  driver.start();
  std::vector<FramePtr> frames;
  const auto start = std::chrono::steady_clock::now();
  while (frames.size() < 20 && std::chrono::steady_clock::now() - start < 20s)
    if (FramePtr f = driver.pop(100ms)) frames.push_back(f);
  ASSERT_GE(frames.size(), 20u) << driver.health().detail;
  // Frames advance: the counter the device drew increases by one per frame; stamps monotonic.
  for (std::size_t i = 1; i < frames.size(); ++i) {
    EXPECT_EQ(sim_camera::read_counter(frames[i]->image),
              sim_camera::read_counter(frames[i - 1]->image) + 1);
    EXPECT_GE(sim_camera::read_counter(frames[i]->image),
              sim_camera::read_counter(frames[i - 1]->image));
    EXPECT_GT(frames[i]->stamp_ns, frames[i - 1]->stamp_ns);
  }
  EXPECT_GE(sim_camera::read_counter(frames.back()->image),
            sim_camera::read_counter(frames.front()->image) + 10);
  EXPECT_EQ(frames.back()->image.cols, 320);
  const hal::DriverHealth alive = driver.health();
  EXPECT_NE(alive.status, hal::HealthStatus::kStale);
  EXPECT_NE(alive.status, hal::HealthStatus::kDead);

  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  bool stale = false;
  for (int i = 0; i < 100 && !stale; ++i) {
    stale = driver.health().status == hal::HealthStatus::kStale ||
            driver.health().status == hal::HealthStatus::kDead;
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(stale);
  const std::int64_t last = driver.health().last_sample_ns;
  EXPECT_NE(driver.health(last + 90'000'000).status, hal::HealthStatus::kStale);
  EXPECT_EQ(driver.health(last + 101'000'000).status, hal::HealthStatus::kStale);
  driver.stop();
}

}  // namespace
}  // namespace zeus::camera
