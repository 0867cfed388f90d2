// Live: the driver reads real zeus-lidar-sim processes over UDP on loopback; killing the
// device raises the health fault within 2x the revolution period.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "zeus/hal/clock.hpp"
#include "zeus/io/udp_socket.hpp"
#include "zeus/lidar/lidar_driver.hpp"

extern char** environ;

namespace zeus::lidar {
namespace {

using namespace std::chrono_literals;

const std::filesystem::path kSim =
    std::filesystem::path(ZEUS_BINARY_DIR) / "bin" / "zeus-lidar-sim";
const std::filesystem::path kCalibration =
    std::filesystem::path(ZEUS_SHARED_DATA) / "velodyne" / "calibration";

// A free loopback UDP port (the kernel picks; closed again before the device binds it).
std::uint16_t free_port() {
  return io::UdpSocket::bind("127.0.0.1:0").local().port();
}

class Process {
 public:
  explicit Process(std::vector<std::string> args) {
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~Process() { stop(); }
  bool running() const { return pid_ > 0; }
  int stop() {
    if (pid_ <= 0) return -1;
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }

 private:
  pid_t pid_ = -1;
};

bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return condition();
}

struct LiveCase {
  std::string model;
  std::string calibration;  // empty = builtin
  Model expected;
  std::size_t min_points;
};

void run_live(const LiveCase& c) {
  ASSERT_TRUE(std::filesystem::exists(kSim)) << kSim;
  const std::uint16_t data_port = free_port(), position_port = free_port();
  LidarDriverConfig config;
  config.name = "lidar_" + c.model;
  config.source =
      "udp:127.0.0.1:" + std::to_string(data_port) + "?position=" + std::to_string(position_port);
  if (!c.calibration.empty()) config.scanner.calibration = load_calibration(c.calibration);
  config.expected_rate_hz = 10.0;
  LidarDriver driver(config);
  driver.start();

  std::vector<std::string> args = {kSim.string(),
                                   "--model",
                                   c.model,
                                   "--data",
                                   "127.0.0.1:" + std::to_string(data_port),
                                   "--position",
                                   "127.0.0.1:" + std::to_string(position_port)};
  if (!c.calibration.empty()) {
    args.push_back("--calibration");
    args.push_back(c.calibration);
  }
  Process sim(args);
  ASSERT_TRUE(sim.running());

  std::vector<CloudPtr> clouds;
  ASSERT_TRUE(wait_until(
      [&] {
        while (CloudPtr cloud = driver.pop()) clouds.push_back(cloud);
        // Position packets come once a second: wait for the GNSS-joined time too.
        return clouds.size() >= 5 && clouds.back()->time_source == TimeSource::kGnssPps;
      },
      10s))
      << driver.health().detail;
  for (std::size_t i = 1; i < clouds.size(); ++i) {
    const PointCloud& cloud = *clouds[i];
    EXPECT_EQ(cloud.model, c.expected);
    EXPECT_GT(cloud.points.size(), c.min_points);
    // Allow a lost packet or two on a loaded machine, never a torn revolution.
    EXPECT_LE(cloud.lost_packets, 3u);
    // Host-anchored stamps (before the first $GPRMC) may jump once when GNSS time arrives.
    if (cloud.time_source == clouds[i - 1]->time_source) {
      EXPECT_NEAR(static_cast<double>(cloud.stamp_ns - clouds[i - 1]->stamp_ns), 1e8, 1e6);
    }
  }
  EXPECT_EQ(clouds.back()->time_source, TimeSource::kGnssPps);
  // Stamps are UTC from the device's GNSS time: close to our own clock.
  const auto now_utc = std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::system_clock::now().time_since_epoch())
                           .count();
  EXPECT_LT(std::llabs(now_utc - clouds.back()->stamp_ns), 2'000'000'000LL);

  hal::DriverHealth health = driver.health();
  EXPECT_NE(health.status, hal::HealthStatus::kStale);
  EXPECT_NE(health.status, hal::HealthStatus::kDead);
  EXPECT_GT(health.samples, 4u);

  // Pull the plug: within 2 periods (200 ms) after the last revolution the fault is raised.
  sim.stop();
  ASSERT_TRUE(wait_until([&] { return driver.health().status == hal::HealthStatus::kStale; }, 1s));
  health = driver.health();
  const std::int64_t last = health.last_sample_ns;
  EXPECT_EQ(driver.health(last + 150'000'000).status == hal::HealthStatus::kStale, false);
  EXPECT_EQ(driver.health(last + 201'000'000).status, hal::HealthStatus::kStale);
  // The detection itself happened in time: we observed it no later than 2 periods + poll.
  EXPECT_LT(hal::monotonic_ns() - last, 2'000'000'000);
  driver.stop();
  EXPECT_EQ(driver.health().status, hal::HealthStatus::kDead);
}

TEST(LidarLive, DriverReadsSimulatedVlp16OverLoopback) {
  run_live({"vlp16", "", Model::kVlp16, 10000});
}

TEST(LidarLive, DriverReadsSimulatedHdl64eS2WithSztakiCalibration) {
  const auto file = kCalibration / "64e_s2.1-sztaki.xml";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "shared corpus not present: " << file;
  run_live({"hdl64e_s2", file.string(), Model::kHdl64eS2, 60000});
}

TEST(LidarLive, SourceThatCannotOpenIsRetriedNotFatal) {
  LidarDriverConfig config;
  config.source = "udp:10.255.255.1:2368";  // not a local address: bind fails
  config.reopen_backoff_ms = 50;
  LidarDriver driver(config);
  driver.start();
  ASSERT_TRUE(wait_until([&] { return driver.health().errors >= 2; }, 2s));
  const hal::DriverHealth health = driver.health();
  EXPECT_EQ(health.status, hal::HealthStatus::kStale);
  EXPECT_NE(health.detail.find("10.255.255.1"), std::string::npos) << health.detail;
  driver.stop();
}

TEST(LidarLive, ThrowingCallbackIsCountedAndTheDriverKeepsGoing) {
  const std::uint16_t data_port = free_port();
  LidarDriverConfig config;
  config.source = "udp:127.0.0.1:" + std::to_string(data_port) + "?position=0";
  std::atomic<int> calls{0};
  LidarDriver driver(config, [&](const CloudPtr&) {
    ++calls;
    throw std::runtime_error("consumer bug");
  });
  driver.start();
  Process sim({kSim.string(), "--model", "vlp16", "--data",
               "127.0.0.1:" + std::to_string(data_port), "--position", "none"});
  ASSERT_TRUE(wait_until([&] { return calls >= 3; }, 10s));
  const hal::DriverHealth health = driver.health();
  EXPECT_GE(health.errors, 2u);
  EXPECT_NE(health.detail.find("consumer bug"), std::string::npos);
}

}  // namespace
}  // namespace zeus::lidar
