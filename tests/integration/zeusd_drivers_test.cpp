// zeusd runs the GNSS, LIDAR and camera drivers against the three
// sensor simulators (real wire formats on loopback), a zeus_client receives the streams, and
// stopping a device raises the health fault within 2x its period (+ one control tick) with the
// configured reaction; restarting the device clears it without restarting zeusd.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>

#include <atomic>
#include <cinttypes>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "../mcap/node_mcap.hpp"
#include "support/bench.hpp"
#include "support/ports.hpp"
#include "zeus/client/client.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/interface/time.hpp"
#include "zeus/safety/transitions.hpp"

namespace zeus::itest {
namespace {

using namespace std::chrono_literals;

constexpr double kRateHz = 10.0;  // GNSS epochs and LIDAR revolutions (600 rpm) per second
constexpr double kPeriodMs = 1000.0 / kRateHz;
// zeusd judges staleness one control tick (10 ms) ahead, so the fault is raised at the last
// tick before the newest sample is 2 periods old: its logged age is in (2P - 10 ms, 2P]. The
// logged age is an upper bound (taken after the step); 10 ms of slack covers a control thread
// preempted on a loaded machine.
constexpr double kTickMs = 10.0;
constexpr double kFaultBudgetMs = 2 * kPeriodMs + kTickMs;
// zeusd's log line for a transition caused by a safe_stop health rule.
const std::string kHealthSafeStop =
    std::string(" to=SAFE_STOP event=") + safety::to_string(safety::Event::kHealthSafeStop) + " ";

std::string missing() {
  std::string m = Bench::missing_binaries();
  for (const char* name : {"zeus-gnss-sim", "zeus-lidar-sim", "zeus-camera-sim"}) {
    if (binary(name).empty()) m += std::string(m.empty() ? "" : ", ") + name;
  }
  return m;
}

// The three simulated devices on ports of their own.
struct Sensors {
  std::uint16_t gnss_port = free_loopback_port(SOCK_STREAM);
  std::uint16_t lidar_port = free_loopback_port(SOCK_DGRAM);
  std::uint16_t position_port = free_loopback_port(SOCK_DGRAM);
  std::uint16_t camera_port = free_loopback_port(SOCK_STREAM);
  std::string lidar_model = "vlp16";
  std::filesystem::path lidar_calibration;  // "" = builtin (VLP-16)
  std::filesystem::path dir;
  std::unique_ptr<ChildProcess> gnss, lidar, camera;
  int starts = 0;

  std::unique_ptr<ChildProcess> run(const std::string& name, std::vector<std::string> argv) {
    argv.insert(argv.begin(), binary("zeus-" + name + "-sim").string());
    auto child = std::make_unique<ChildProcess>(
        argv, dir / (name + "-sim-" + std::to_string(++starts) + ".log"));
    child->set_nice(-5);
    return child;
  }
  void start_gnss() {
    gnss = run("gnss", {"--output", "tcp-listen:127.0.0.1:" + std::to_string(gnss_port),
                        "--rate-hz", "10"});
  }
  void start_lidar() {
    std::vector<std::string> argv = {"--model",    lidar_model,
                                     "--rpm",      "600",
                                     "--data",     "127.0.0.1:" + std::to_string(lidar_port),
                                     "--position", "127.0.0.1:" + std::to_string(position_port)};
    if (!lidar_calibration.empty()) {
      argv.insert(argv.end(), {"--calibration", lidar_calibration.string()});
    }
    lidar = run("lidar", argv);
  }
  void start_camera() {
    camera = run("camera", {"--port", std::to_string(camera_port), "--width", "320", "--height",
                            "240", "--rate", "10"});
  }
  void start_all() {
    start_gnss();
    start_lidar();
    start_camera();
  }
  ~Sensors() {
    for (auto* child : {&gnss, &lidar, &camera}) {
      if (!*child) continue;
      (*child)->signal(SIGCONT);
      (*child)->signal(SIGTERM);
      (*child)->wait(5s);
    }
  }

  std::string yaml(const std::string& gnss_reaction, const std::string& lidar_reaction) const {
    return "drivers:\n"
           "  - {name: gnss, kind: gnss, uri: \"tcp:127.0.0.1:" +
           std::to_string(gnss_port) +
           "?backoff_ms=50&max_backoff_ms=200\", expected_rate_hz: 10, reaction: " + gnss_reaction +
           "}\n" +
           "  - {name: lidar, kind: lidar, uri: \"udp:127.0.0.1:" + std::to_string(lidar_port) +
           "?position=" + std::to_string(position_port) +
           "\", expected_rate_hz: 10, model: " + lidar_model +
           (lidar_calibration.empty() ? ""
                                      : ", calibration: \"" + lidar_calibration.string() + "\"") +
           ", reaction: " + lidar_reaction + "}\n" +
           "  - {name: front, kind: camera, uri: \"mjpeg:http://127.0.0.1:" +
           std::to_string(camera_port) +
           "/stream.mjpg\", expected_rate_hz: 10, width: 320, height: 240, jpeg: true, "
           "reaction: warn}\n";
  }
};

std::string health_line(const std::string& name, const std::string& status) {
  return "driver_health name=" + name + " status=" + status + " ";
}

// Waits for a "driver_health name=N status=S" line logged after byte `since` of zeusd's log
// and returns its age_ms: how old the newest sample was when the control step first saw the
// new status.
std::optional<double> wait_for_health(ChildProcess& zeusd, const std::string& name,
                                      const std::string& status, std::size_t since,
                                      std::chrono::milliseconds timeout) {
  const std::string needle = health_line(name, status);
  const auto found = [&](const std::string& log) {
    return log.size() > since && log.find(needle, since) != std::string::npos;
  };
  if (!zeusd.wait_for_log(found, timeout)) return std::nullopt;
  const std::string log = zeusd.log();
  const std::size_t at = log.find(needle, since);
  std::smatch m;
  const std::string line = log.substr(at, log.find('\n', at) - at);
  if (!std::regex_search(line, m, std::regex("age_ms=(-?[0-9.]+)"))) return std::nullopt;
  return std::stod(m[1]);
}

// Where zeusd's log ends now: health lines after it belong to what the test does next.
std::size_t log_mark(ChildProcess& zeusd) {
  return zeusd.log().size();
}

// What a client receives on the three streams.
struct Received {
  std::mutex mutex;
  std::uint64_t fixes = 0, clouds = 0, images = 0, jpegs = 0;
  std::int64_t last_cloud_wall_ns = 0;
  double lat = 0, lon = 0;
  std::int8_t fix_status = -2;
  std::uint32_t cloud_width = 0, point_step = 0, data_size = 0, image_w = 0, image_h = 0,
                image_bytes = 0;
  std::vector<std::string> fields;
  std::string encoding, jpeg_format;
  bool jpeg_magic = false;
};

class Subscriber {
 public:
  Subscriber(const Bench& bench, Received& r) : car_(config(bench)) {
    fix_ = car_.gnss_fix("gnss", [&r](const interface::NavSatFix& f) {
      std::lock_guard lock(r.mutex);
      ++r.fixes;
      r.lat = f.latitude;
      r.lon = f.longitude;
      r.fix_status = f.status.status;
    });
    cloud_ = car_.point_cloud("lidar", [&r](const interface::PointCloud2& c) {
      std::lock_guard lock(r.mutex);
      ++r.clouds;
      r.last_cloud_wall_ns = hal::realtime_ns();
      r.cloud_width = c.width * c.height;
      r.point_step = c.point_step;
      r.data_size = c.data._length;
      r.fields.clear();
      for (std::uint32_t i = 0; i < c.fields._length; ++i)
        r.fields.emplace_back(c.fields._buffer[i].name);
    });
    image_ = car_.image("front", [&r](const interface::Image& i) {
      std::lock_guard lock(r.mutex);
      ++r.images;
      r.image_w = i.width;
      r.image_h = i.height;
      r.image_bytes = i.data._length;
      r.encoding = i.encoding;
    });
    jpeg_ = car_.compressed_image("front", [&r](const interface::CompressedImage& i) {
      std::lock_guard lock(r.mutex);
      ++r.jpegs;
      r.jpeg_format = i.format;
      r.jpeg_magic = i.data._length > 2 && i.data._buffer[0] == 0xFF && i.data._buffer[1] == 0xD8;
    });
  }

 private:
  static client::ClientConfig config(const Bench& bench) {
    client::ClientConfig c;
    c.name = "sensor-subscriber";
    c.dds.domain_id = bench.domain();
    return c;
  }
  client::Client car_;
  std::unique_ptr<client::Stream<interface::NavSatFix>> fix_;
  std::unique_ptr<client::Stream<interface::PointCloud2>> cloud_;
  std::unique_ptr<client::Stream<interface::Image>> image_;
  std::unique_ptr<client::Stream<interface::CompressedImage>> jpeg_;
};

template <typename Pred>
bool eventually(Pred pred, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return pred();
}

TEST(ZeusdDrivers, StreamsAllSensorsAndRecoversFromDevicesThatStopOrStartLate) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  Sensors sensors;
  // The GNSS receiver is absent when zeusd starts: zeusd must start anyway and keep retrying.
  BenchOptions options;
  options.extra_yaml = sensors.yaml("warn", "warn");
  Bench bench("drivers-streams", options);
  sensors.dir = bench.dir();
  sensors.start_lidar();
  sensors.start_camera();
  Received r;
  Subscriber subscriber(bench, r);
  std::this_thread::sleep_for(500ms);
  ASSERT_TRUE(bench.zeusd().running()) << bench.zeusd().log();
  sensors.start_gnss();

  ASSERT_TRUE(eventually(
      [&] {
        std::lock_guard lock(r.mutex);
        return r.fixes >= 5 && r.clouds >= 5 && r.images >= 5 && r.jpegs >= 5;
      },
      20s))
      << "fixes=" << r.fixes << " clouds=" << r.clouds << " images=" << r.images
      << " jpegs=" << r.jpegs << "\n"
      << bench.zeusd().log();
  {
    std::lock_guard lock(r.mutex);
    // NavSatFix from the simulated receiver's circle around its origin.
    EXPECT_NEAR(r.lat, 43.6629, 0.001);
    EXPECT_NEAR(r.lon, -79.3957, 0.001);
    EXPECT_GE(r.fix_status, 0);
    // A VLP-16 revolution at 600 rpm: at most 16 x 1808 firings, most of them hitting the scene.
    std::printf("cloud: %u points, %u bytes; image %ux%u %s\n", r.cloud_width, r.data_size,
                r.image_w, r.image_h, r.encoding.c_str());
    EXPECT_GT(r.cloud_width, 10'000u);
    EXPECT_LE(r.cloud_width, 16u * 1900u);
    EXPECT_EQ(r.point_step, 24u);
    EXPECT_EQ(r.data_size, r.cloud_width * r.point_step);
    for (const char* f : {"x", "y", "z", "intensity", "ring", "time"}) {
      EXPECT_NE(std::find(r.fields.begin(), r.fields.end(), f), r.fields.end()) << f;
    }
    EXPECT_EQ(r.image_w, 320u);
    EXPECT_EQ(r.image_h, 240u);
    EXPECT_EQ(r.encoding, "rgb8");
    EXPECT_EQ(r.image_bytes, 320u * 240u * 3u);
    EXPECT_EQ(r.jpeg_format, "jpeg");
    EXPECT_TRUE(r.jpeg_magic);
  }
  ASSERT_TRUE(wait_for_health(bench.zeusd(), "gnss", "ok", 0, 5s)) << bench.zeusd().log();
  ASSERT_TRUE(wait_for_health(bench.zeusd(), "lidar", "ok", 0, 5s)) << bench.zeusd().log();

  // Kill the LIDAR: stale within 2 periods; the supervisor status says so; `warn` changes no mode.
  const std::size_t before_lidar_kill = log_mark(bench.zeusd());
  sensors.lidar->signal(SIGKILL);
  const auto lidar_age = wait_for_health(bench.zeusd(), "lidar", "stale", before_lidar_kill, 3s);
  ASSERT_TRUE(lidar_age.has_value()) << bench.zeusd().log();
  std::printf("lidar killed: stale seen %.1f ms after its last revolution\n", *lidar_age);
  ::testing::Test::RecordProperty("lidar_fault_age_ms", std::to_string(*lidar_age));
  EXPECT_GT(*lidar_age, 2 * kPeriodMs - kTickMs);
  EXPECT_LE(*lidar_age, kFaultBudgetMs);
  EXPECT_EQ(bench.zeusd().log().find(" to=SAFE_STOP "), std::string::npos);

  // Freeze the GNSS receiver (connection stays up, bytes stop).
  const std::size_t before_gnss_stop = log_mark(bench.zeusd());
  sensors.gnss->signal(SIGSTOP);
  const auto gnss_age = wait_for_health(bench.zeusd(), "gnss", "stale", before_gnss_stop, 3s);
  ASSERT_TRUE(gnss_age.has_value()) << bench.zeusd().log();
  std::printf("gnss frozen: stale seen %.1f ms after its last fix\n", *gnss_age);
  ::testing::Test::RecordProperty("gnss_fault_age_ms", std::to_string(*gnss_age));
  EXPECT_LE(*gnss_age, kFaultBudgetMs);

  // Kill the camera (its MJPEG connection drops mid-stream).
  const std::size_t before_camera_kill = log_mark(bench.zeusd());
  sensors.camera->signal(SIGKILL);
  const auto camera_age = wait_for_health(bench.zeusd(), "front", "stale", before_camera_kill, 3s);
  ASSERT_TRUE(camera_age.has_value()) << bench.zeusd().log();
  std::printf("camera killed: stale seen %.1f ms after its last frame\n", *camera_age);
  EXPECT_LE(*camera_age, kFaultBudgetMs);

  // All restored without touching zeusd: the driver reconnects / the source is reopened.
  const std::size_t before_restart = log_mark(bench.zeusd());
  sensors.gnss->signal(SIGCONT);
  sensors.start_lidar();
  sensors.start_camera();
  EXPECT_TRUE(wait_for_health(bench.zeusd(), "front", "ok", before_restart, 10s))
      << bench.zeusd().log();
  EXPECT_TRUE(wait_for_health(bench.zeusd(), "gnss", "ok", before_restart, 5s))
      << bench.zeusd().log();
  EXPECT_TRUE(wait_for_health(bench.zeusd(), "lidar", "ok", before_restart, 10s))
      << bench.zeusd().log();
  std::uint64_t clouds_before = 0;
  {
    std::lock_guard lock(r.mutex);
    clouds_before = r.clouds;
  }
  EXPECT_TRUE(eventually(
      [&] {
        std::lock_guard lock(r.mutex);
        return r.clouds >= clouds_before + 3;
      },
      5s));
  EXPECT_TRUE(bench.zeusd().running());
}

// Engages a commander once the GNSS is healthy (a safe_stop rule refuses to engage without).
std::unique_ptr<ChildProcess> drive(Bench& bench, const std::string& name, double speed_mps,
                                    std::vector<std::string> args) {
  auto commander = bench.start_commander(name, std::move(args));
  // A starved commander would trip the command watchdog and hide the reaction under test.
  commander->set_nice(-10);
  EXPECT_TRUE(bench.wait_for_mode(safety::Mode::kEngaged, 15s))
      << bench.zeusd().log() << commander->log();
  EXPECT_TRUE(
      bench.wait_for_sim([&](const auto& s) { return s.value("speed_mps", 0.0) > speed_mps; }, 20s))
      << bench.control().state().dump();
  return commander;
}

TEST(ZeusdDrivers, StalledGnssWhileEngagedSafeStops) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  Sensors sensors;
  BenchOptions options;
  options.extra_yaml = sensors.yaml("safe_stop", "warn");
  Bench bench("drivers-safe-stop", options);
  sensors.dir = bench.dir();
  sensors.start_all();
  ASSERT_TRUE(wait_for_health(bench.zeusd(), "gnss", "ok", 0, 10s)) << bench.zeusd().log();
  auto commander = drive(bench, "drive", 1.0, {"--cruise", "3.0"});

  const std::int64_t stopped_wall_ns = hal::realtime_ns();
  const std::size_t before_gnss_stop = log_mark(bench.zeusd());
  sensors.gnss->signal(SIGSTOP);
  // The transition is the health rule's (event health_safe_stop), not a command timeout.
  ASSERT_TRUE(bench.zeusd().wait_for_log(kHealthSafeStop, 3s)) << bench.zeusd().log();
  const auto age = wait_for_health(bench.zeusd(), "gnss", "stale", before_gnss_stop, 1s);
  ASSERT_TRUE(age.has_value()) << bench.zeusd().log();
  EXPECT_LE(*age, kFaultBudgetMs);
  // On the bus: the first command frame of the safe-stop ramp (accel departing downwards).
  std::this_thread::sleep_for(300ms);
  const auto accel = bench.probe().signal("DBW_AccelCmd", "AccelCmd", stopped_wall_ns);
  ASSERT_FALSE(accel.empty());
  std::optional<std::int64_t> first;
  for (const auto& s : accel) {
    if (s.value < accel.front().value - 0.01) {
      first = s.stamp_ns;
      break;
    }
  }
  ASSERT_TRUE(first.has_value()) << "no safe-stop frame on the bus";
  const double latency_ms = static_cast<double>(*first - stopped_wall_ns) / 1e6;
  std::printf(
      "gnss frozen while engaged: stale %.1f ms after the last fix, first safe-stop frame "
      "%.1f ms after SIGSTOP\n",
      *age, latency_ms);
  ::testing::Test::RecordProperty("gnss_safe_stop_frame_ms", std::to_string(latency_ms));
  // The last fix came at most one period before SIGSTOP.
  EXPECT_LE(latency_ms, kFaultBudgetMs + 10.0);
  EXPECT_TRUE(bench.wait_for_sim(
      [](const auto& s) { return std::abs(s.value("speed_mps", 1.0)) < 0.05; }, 10s));

  const std::size_t before_gnss_resume = log_mark(bench.zeusd());
  sensors.gnss->signal(SIGCONT);
  EXPECT_TRUE(wait_for_health(bench.zeusd(), "gnss", "ok", before_gnss_resume, 5s))
      << bench.zeusd().log();
  commander->signal(SIGTERM);
  commander->wait(5s);
}

TEST(ZeusdDrivers, DeadLidarWithSlowReactionCapsTheSpeed) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  Sensors sensors;
  BenchOptions options;
  options.extra_yaml = sensors.yaml("warn", "slow");
  Bench bench("drivers-slow", options);
  sensors.dir = bench.dir();
  sensors.start_all();
  ASSERT_TRUE(wait_for_health(bench.zeusd(), "lidar", "ok", 0, 10s)) << bench.zeusd().log();
  const double cap = bench.profile().limits.slow_speed_mps;
  auto commander =
      drive(bench, "fast", cap + 0.5, {"--accel", "1.5", "--cruise", std::to_string(cap + 3.0)});

  const std::int64_t killed_wall_ns = hal::realtime_ns();
  const std::size_t before_lidar_kill = log_mark(bench.zeusd());
  sensors.lidar->signal(SIGKILL);
  const auto age = wait_for_health(bench.zeusd(), "lidar", "stale", before_lidar_kill, 3s);
  ASSERT_TRUE(age.has_value()) << bench.zeusd().log();
  EXPECT_LE(*age, kFaultBudgetMs);
  // Above the cap the core commands the overspeed deceleration instead of the client's accel.
  std::this_thread::sleep_for(1500ms);
  const auto accel = bench.probe().signal("DBW_AccelCmd", "AccelCmd", killed_wall_ns);
  ASSERT_FALSE(accel.empty());
  const double overspeed_decel = bench.profile().limits.overspeed_decel_mps2;
  EXPECT_TRUE(std::any_of(accel.begin(), accel.end(),
                          [&](const auto& s) { return s.value <= -overspeed_decel + 0.05; }))
      << "no capped command after the LIDAR died; first " << accel.front().value;
  EXPECT_EQ(bench.zeusd().log().find(kHealthSafeStop), std::string::npos)
      << "slow must not stop the car";

  const std::size_t before_restart = log_mark(bench.zeusd());
  sensors.start_lidar();
  EXPECT_TRUE(wait_for_health(bench.zeusd(), "lidar", "ok", before_restart, 10s))
      << bench.zeusd().log();
  commander->signal(SIGTERM);
  commander->wait(5s);
}

// zeusd's deadline overruns so far (the newest status line's count).
std::uint64_t overruns_so_far(ChildProcess& zeusd) {
  const std::string log = zeusd.log();
  const auto at = log.rfind(" overruns=");
  return at == std::string::npos ? 0 : std::stoull(log.substr(at + 10));
}

// The HDL-64E S2 through the sztaki calibration: ~2.9 MB per revolution, published from the
// worker thread. The clouds must arrive whole, and streaming them to a subscriber must not make
// the control loop miss more deadlines than the same zeusd decoding the same clouds with no
// subscriber (measured in the same run, so machine load affects both phases alike).
TEST(ZeusdDrivers, Hdl64CloudsReachTheClientWithoutDelayingTheControlTick) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  const auto calibration =
      std::filesystem::path(ZEUS_SHARED_DATA) / "velodyne" / "calibration" / "64e_s2.1-sztaki.xml";
  if (!std::filesystem::exists(calibration)) GTEST_SKIP() << "shared corpus not present";
  Sensors sensors;
  sensors.lidar_model = "hdl64e_s2";
  sensors.lidar_calibration = calibration;
  BenchOptions options;
  options.extra_yaml = sensors.yaml("warn", "warn");
  Bench bench("drivers-hdl64", options);
  sensors.dir = bench.dir();
  sensors.start_all();
  ASSERT_TRUE(wait_for_health(bench.zeusd(), "lidar", "ok", 0, 10s)) << bench.zeusd().log();
  constexpr auto kPhase = 4s;
  constexpr double kTicks = 400.0;  // per phase at 100 Hz

  // Phase 1: clouds decoded, nobody subscribed (Cyclone sends nothing).
  const std::uint64_t quiet_start = overruns_so_far(bench.zeusd());
  std::this_thread::sleep_for(kPhase);
  const std::uint64_t quiet = overruns_so_far(bench.zeusd()) - quiet_start;

  // Phase 2: the same, streamed to a subscriber.
  Received r;
  Subscriber subscriber(bench, r);
  ASSERT_TRUE(eventually(
      [&] {
        std::lock_guard lock(r.mutex);
        return r.clouds >= 5;
      },
      30s))
      << "clouds=" << r.clouds << "\n"
      << bench.zeusd().log();
  const std::uint64_t streaming_start = overruns_so_far(bench.zeusd());
  std::uint64_t clouds_start = 0;
  {
    std::lock_guard lock(r.mutex);
    clouds_start = r.clouds;
  }
  std::this_thread::sleep_for(kPhase);
  const std::uint64_t streaming = overruns_so_far(bench.zeusd()) - streaming_start;
  std::uint32_t points = 0, bytes = 0;
  std::uint64_t clouds = 0;
  {
    std::lock_guard lock(r.mutex);
    points = r.cloud_width;
    bytes = r.data_size;
    clouds = r.clouds - clouds_start;
  }
  // 64 lasers x ~2083 firings at 600 rpm; most of the simulated scene returns.
  EXPECT_GT(points, 60'000u);
  EXPECT_LE(points, 64u * 2100u);
  EXPECT_EQ(bytes, points * 24u);
  EXPECT_GE(clouds, 20u) << "~40 revolutions were sent in " << kPhase.count() << " s";
  std::printf("HDL-64E: %u points (%.2f MB) per cloud, %" PRIu64
              " clouds in %lld s; deadline overruns per %.0f ticks: %" PRIu64
              " without a subscriber, %" PRIu64 " while streaming\n",
              points, bytes / 1e6, clouds, static_cast<long long>(kPhase.count()), kTicks, quiet,
              streaming);
  ::testing::Test::RecordProperty("hdl64_overruns_quiet", std::to_string(quiet));
  ::testing::Test::RecordProperty("hdl64_overruns_streaming", std::to_string(streaming));
  // Allowance: 2% of the ticks for the streaming phase's extra CPU on a 2-core machine.
  EXPECT_LE(static_cast<double>(streaming), static_cast<double>(quiet) + 0.02 * kTicks);
}

// zeusd --record-mcap on the bench with every sensor: the recording (a bounded few seconds)
// opens in @mcap/core with every CRC and index checked, and every message decodes against its
// ROS 2 schema (CDR) or its JSON schema (CAN frames).
TEST(ZeusdDrivers, McapRecordingOpensAndEveryMessageDecodes) {
  ZEUS_SKIP_UNLESS_BUILT(missing());
  std::string why;
  const auto modules = zeus::testing::mcap_node_modules(why);
  if (modules.empty()) GTEST_SKIP() << why;
  Sensors sensors;
  const auto dir = test_dir("drivers-mcap") / "mcap";
  std::filesystem::remove_all(dir);
  BenchOptions options;
  options.extra_yaml = sensors.yaml("warn", "warn");
  options.zeusd_args = {"--record-mcap", dir.string()};
  Bench bench("drivers-mcap", options);
  sensors.dir = bench.dir();
  sensors.start_all();
  ASSERT_TRUE(wait_for_health(bench.zeusd(), "lidar", "ok", 0, 20s)) << bench.zeusd().log();
  ASSERT_TRUE(wait_for_health(bench.zeusd(), "gnss", "ok", 0, 20s)) << bench.zeusd().log();
  std::this_thread::sleep_for(3s);  // a bounded recording: a few seconds of every stream
  bench.zeusd().signal(SIGTERM);
  ASSERT_EQ(bench.zeusd().exit_code(20s).value_or(-1), 0) << bench.zeusd().log();
  ASSERT_NE(bench.zeusd().log().find("mcap_recording_stopped"), std::string::npos)
      << bench.zeusd().log();

  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".mcap") files.push_back(entry.path());
  ASSERT_FALSE(files.empty()) << "no .mcap in " << dir;
  std::string report;
  const int rc = zeus::testing::check_mcap(modules, files, dir / "check.json", report);
  ASSERT_EQ(rc, 0) << report;
  const auto summary = nlohmann::json::parse(report);
  std::printf("mcap: %s\n", summary["topics"].dump().c_str());
  for (const char* topic :
       {"rt/zeus/vehicle/state", "rt/zeus/supervisor/status", "rt/zeus/lidar/lidar/points",
        "rt/zeus/gnss/gnss/fix", "rt/zeus/camera/front/image_raw/compressed"})
    EXPECT_GT(summary["topics"].value(topic, 0), 0) << topic << "\n" << report;
  bool can = false;
  for (const auto& [topic, count] : summary["topics"].items())
    can |= topic.rfind("can/", 0) == 0 && count.get<int>() > 0;
  EXPECT_TRUE(can) << report;
  EXPECT_EQ(summary["first"]["rt/zeus/supervisor/status"].value("vehicle_profile", ""), "zeus_dbw")
      << report;
}

}  // namespace
}  // namespace zeus::itest
