// The real driver reading the real zeus-gnss-sim process over TCP and over a pty: fixes land
// on the simulated circle, and silencing the device raises the health fault within 2x period.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "zeus/gnss/decoder.hpp"
#include "zeus/gnss/gnss_driver.hpp"

extern char** environ;

namespace zeus::gnss {
namespace {

using Clock = std::chrono::steady_clock;
using zeus::hal::HealthStatus;

constexpr double kOriginLat = 43.6629;
constexpr double kOriginLon = -79.3957;
constexpr double kOriginAlt = 76.0;

class SimProcess {
 public:
  explicit SimProcess(std::vector<std::string> args) {
    const std::string binary = std::string(ZEUS_BINARY_DIR) + "/bin/zeus-gnss-sim";
    int out[2];
    if (::pipe(out) != 0) throw std::runtime_error("pipe");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    args.insert(args.begin(), binary);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, binary.c_str(), &actions, nullptr, argv.data(), environ) != 0) {
      throw std::runtime_error("cannot spawn " + binary);
    }
    posix_spawn_file_actions_destroy(&actions);
    ::close(out[1]);
    // First stdout line: "endpoint <where>".
    std::string line;
    char c = 0;
    while (::read(out[0], &c, 1) == 1 && c != '\n') line += c;
    ::close(out[0]);
    if (!line.starts_with("endpoint ")) throw std::runtime_error("sim said '" + line + "'");
    endpoint_ = line.substr(9);
  }
  ~SimProcess() { stop(); }
  const std::string& endpoint() const { return endpoint_; }
  void signal(int sig) const { ::kill(pid_, sig); }
  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
  std::string endpoint_;
};

struct Collected {
  std::mutex mutex;
  std::vector<GnssFix> fixes;
  std::vector<GnssLocalPosition> local;
  int attitudes = 0;
  int imus = 0;
  int headings = 0;
  void operator()(const GnssSample& s) {
    std::lock_guard lock(mutex);
    if (const auto* f = std::get_if<GnssFix>(&s)) fixes.push_back(*f);
    if (const auto* p = std::get_if<GnssLocalPosition>(&s)) local.push_back(*p);
    attitudes += std::holds_alternative<GnssAttitude>(s);
    imus += std::holds_alternative<GnssImu>(s);
    headings += std::holds_alternative<GnssHeading>(s);
  }
  std::size_t fix_count() {
    std::lock_guard lock(mutex);
    return fixes.size();
  }
};

GnssDriverConfig driver_config(const std::string& uri) {
  GnssDriverConfig c;
  c.uri = uri;
  c.expected_rate_hz = 10.0;
  c.local_frame = LocalFrameConfig{kOriginLat, kOriginLon, kOriginAlt, {0, 0, 0}};
  return c;
}

bool wait_for(const std::function<bool()>& done, int timeout_ms) {
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!done()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

void expect_on_circle(Collected& got, double radius_m) {
  std::lock_guard lock(got.mutex);
  ASSERT_FALSE(got.local.empty());
  for (const auto& p : got.local) {
    EXPECT_NEAR(std::hypot(p.east_m, p.north_m), radius_m, 0.01);
    EXPECT_NEAR(p.up_m, 0.0, 0.01);
  }
}

// Silences the device and measures how long until the driver's health says stale.
void expect_fault_within_two_periods(GnssDriver& driver, const std::function<void()>& silence) {
  ASSERT_EQ(driver.health().status, HealthStatus::kOk) << driver.health().detail;
  const auto silenced = Clock::now();
  silence();
  ASSERT_TRUE(wait_for(
      [&] {
        return driver.health().status == HealthStatus::kStale ||
               driver.health().status == HealthStatus::kDead;
      },
      2000));
  const double fault_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - silenced).count();
  std::printf("[ live     ] fault raised %.1f ms after the device went silent (limit 200 ms)\n",
              fault_ms);
  // The last epoch came at most one period before the silence: fault at <= 2 periods after
  // it; 20 ms covers the scheduler on a loaded 2-core machine.
  EXPECT_LE(fault_ms, 200.0 + 20.0);
}

TEST(GnssLive, NmeaOverTcpFollowsTheCircleAndPausingRaisesTheFault) {
  SimProcess sim({"-o", "tcp-listen:127.0.0.1:0", "-p", "nmea", "-t", "circle", "-r", "10",
                  "--radius-m", "20"});
  Collected got;
  GnssDriver driver(driver_config("tcp:" + sim.endpoint()), std::ref(got));
  driver.start();
  ASSERT_TRUE(wait_for([&] { return got.fix_count() >= 12; }, 5000));
  expect_on_circle(got, 20.0);
  {
    std::lock_guard lock(got.mutex);
    for (const auto& f : got.fixes) {
      EXPECT_EQ(f.type, FixType::kRtkFixed);
      EXPECT_EQ(f.dimension, 3);
      EXPECT_EQ(f.satellites_used, 14);
      EXPECT_NEAR(std::sqrt(f.covariance_enu_m2[0]), 0.02, 1e-6);
      EXPECT_TRUE(f.utc_has_date);
    }
    EXPECT_GE(got.headings, 10);
  }
  const auto h = driver.health();
  EXPECT_NEAR(h.measured_rate_hz, 10.0, 2.0);
  EXPECT_EQ(h.errors, 0U) << h.detail;
  expect_fault_within_two_periods(driver, [&] { sim.signal(SIGUSR1); });
  sim.signal(SIGUSR1);  // resume
  EXPECT_TRUE(wait_for([&] { return driver.health().status == HealthStatus::kOk; }, 2000));
  driver.stop();
}

TEST(GnssLive, Oem7BinaryOverAPtyAndStoppingTheSimRaisesTheFault) {
  const auto link =
      std::filesystem::temp_directory_path() / ("zeus_gnss_live_" + std::to_string(::getpid()));
  SimProcess sim({"-o", "pty:" + link.string(), "-p", "oem7-binary", "-t", "circle", "-r", "10",
                  "--radius-m", "20"});
  ASSERT_EQ(sim.endpoint(), link.string());
  Collected got;
  GnssDriver driver(driver_config("serial:" + link.string() + "?baud=460800"), std::ref(got));
  driver.start();
  ASSERT_TRUE(wait_for([&] { return got.fix_count() >= 24; }, 5000));  // BESTPOS + INSPVAX
  expect_on_circle(got, 20.0);
  {
    std::lock_guard lock(got.mutex);
    EXPECT_GE(got.attitudes, 10);
    EXPECT_GE(got.imus, 10);
    EXPECT_GE(got.headings, 10);
  }
  EXPECT_EQ(driver.decoder_stats().error_total(), 0U) << driver.decoder_stats().last_error;
  expect_fault_within_two_periods(driver, [&] { sim.stop(); });
  driver.stop();
}

TEST(GnssLive, Oem7AsciiOverTcpAndTheDriverReconnectsToARestartedSim) {
  auto sim = std::make_unique<SimProcess>(std::vector<std::string>{
      "-o", "tcp-listen:127.0.0.1:0", "-p", "oem7-ascii", "-t", "static", "-r", "10"});
  const std::string endpoint = sim->endpoint();
  Collected got;
  auto config = driver_config("tcp:" + endpoint + "?backoff_ms=20&max_backoff_ms=100");
  GnssDriver driver(config, std::ref(got));
  driver.start();
  ASSERT_TRUE(wait_for([&] { return got.fix_count() >= 10; }, 5000));
  EXPECT_EQ(driver.decoder_stats().error_total(), 0U) << driver.decoder_stats().last_error;
  {
    std::lock_guard lock(got.mutex);
    EXPECT_NEAR(got.fixes.back().lat_deg, kOriginLat, 1e-9);
    EXPECT_NEAR(got.fixes.back().alt_hae_m, kOriginAlt, 1e-3);
  }
  sim.reset();
  ASSERT_TRUE(wait_for([&] { return driver.health().status == HealthStatus::kStale; }, 2000));
  const auto before = got.fix_count();
  sim = std::make_unique<SimProcess>(std::vector<std::string>{
      "-o", "tcp-listen:" + endpoint, "-p", "oem7-ascii", "-t", "static", "-r", "10"});
  EXPECT_TRUE(wait_for([&] { return got.fix_count() >= before + 5; }, 5000));
  EXPECT_EQ(driver.health().status, HealthStatus::kOk);
  driver.stop();
}

TEST(GnssLive, EpollStyleDriverWithQueueReadsAFileReplay) {
  // The daemon may run the driver from its own loop: fd() + poll_once() + drain().
  const auto path = std::filesystem::temp_directory_path() /
                    ("zeus_gnss_replay_" + std::to_string(::getpid()) + ".nmea");
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("$GNGGA,171926.00,4404.14063,N,12118.85478,W,1,12,0.91,1147.2,M,-21.3,M,,*44\r\n",
               f);
    std::fputs("$GNGGA,171927.00,4404.14058,N,12118.85475,W,1,12,0.91,1147.0,M,-21.3,M,,*42\r\n",
               f);
    std::fclose(f);
  }
  GnssDriverConfig config;
  config.uri = "file:" + path.string();
  GnssDriver driver(config);
  while (driver.poll_once()) {
  }
  const auto samples = driver.drain();
  int fixes = 0;
  for (const auto& s : samples) fixes += std::holds_alternative<GnssFix>(s);
  EXPECT_EQ(fixes, 2);
  EXPECT_EQ(driver.health().status, HealthStatus::kDead);  // the file ended
  std::filesystem::remove(path);
}

TEST(GnssLive, TheLastEpochOfAFileReplayIsPublished) {
  // The first epoch teaches the decoder that RMC ends a cycle; the file ends before the second
  // epoch's RMC, so that epoch is complete only at the end of the input. The driver must hand
  // out what the decoder publishes then, as a whole-file decode does.
  const std::string text =
      "$GNGGA,171926.00,4404.14063,N,12118.85478,W,1,12,0.91,1147.2,M,-21.3,M,,*44\r\n"
      "$GNRMC,171926.00,A,4404.14063,N,12118.85478,W,0.02,,230394,,,A,V*38\r\n"
      "$GNGGA,171927.00,4404.14058,N,12118.85475,W,1,12,0.91,1147.2,M,-21.3,M,,*40\r\n";
  const auto path = std::filesystem::temp_directory_path() /
                    ("zeus_gnss_last_epoch_" + std::to_string(::getpid()) + ".nmea");
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
  int expected = 0;
  const auto count = [&expected](const GnssSample& s) {
    expected += std::holds_alternative<GnssFix>(s);
  };
  GnssDecoder whole;
  whole.feed({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}, 0, count);
  whole.finish(count);
  ASSERT_EQ(expected, 2);

  GnssDriverConfig config;
  config.uri = "file:" + path.string();
  GnssDriver driver(config);
  while (driver.poll_once()) {
  }
  int fixes = 0;
  for (const auto& s : driver.drain()) fixes += std::holds_alternative<GnssFix>(s);
  EXPECT_EQ(fixes, expected);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace zeus::gnss
