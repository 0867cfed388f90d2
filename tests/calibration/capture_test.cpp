// zeus-calib capture as a real process on a real DDS domain: the world simulator's camera and
// LIDAR renderers see a checkerboard in front of the car, and their frames and clouds are
// published on zeusd's topics (rt/zeus/camera/front/image_raw, rt/zeus/lidar/lidar/points) in
// zeusd's message layout. While the board moves nothing is saved; each time it stands still one
// pair is, which the extrinsics reader then loads with the board's corners and returns.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "support/child_process.hpp"
#include "zeus/calibration/cloud_io.hpp"
#include "zeus/calibration/corners.hpp"
#include "zeus/calibration/result_io.hpp"
#include "zeus/interface/dds_config.hpp"
#include "zeus/interface/endpoint.hpp"
#include "zeus/interface/messages.hpp"
#include "zeus/interface/qos.hpp"
#include "zeus/interface/topics.hpp"
#include "zeus/sim_world/camera_renderer.hpp"
#include "zeus/sim_world/scene.hpp"
#include "zeus/testing/dds_domain.hpp"

namespace zc = zeus::calibration;
namespace sw = zeus::sim_world;
namespace zi = zeus::interface;
using namespace std::chrono_literals;

namespace {

constexpr double kDeg = M_PI / 180.0;

// 8x6 squares (7x5 inner corners) of 10 cm on a 5 cm margin, facing the car, `lateral` m left
// of the camera's axis at 3 m.
sw::Checkerboard board_at(double lateral) {
  sw::Checkerboard b;
  b.columns = 8;
  b.rows = 6;
  b.square_m = 0.1;
  b.margin_m = 0.05;
  b.pose = sw::forward_camera_mount({3.0, 0.4 + lateral, 1.5 + 0.3});
  return b;
}

// A VLP-16 sweep 1.8 m above the ground, as zeusd publishes it: x y z intensity (float32) and
// ring (uint16), 18 bytes per point.
struct CloudMessage {
  std::vector<std::uint8_t> data;
  zi::PointField fields[5];
  zi::PointCloud2 message{};
};

void render_cloud(const sw::Scene& scene, CloudMessage& out) {
  const sw::BruteForceCaster caster(scene);
  const sw::Vec3 origin{0, 0, 1.8};
  out.data.clear();
  std::size_t count = 0;
  for (int ring = 0; ring < 16; ++ring) {
    const double elevation = (-15.0 + 2.0 * ring) * kDeg;
    for (double azimuth = -60 * kDeg; azimuth <= 60 * kDeg; azimuth += 0.2 * kDeg) {
      const sw::Vec3 dir{std::cos(elevation) * std::cos(azimuth),
                         std::cos(elevation) * std::sin(azimuth), std::sin(elevation)};
      const auto hit = caster.cast(origin, dir, 100.0);
      if (!hit) continue;
      const float p[4] = {static_cast<float>(dir.x * hit->distance_m),
                          static_cast<float>(dir.y * hit->distance_m),
                          static_cast<float>(dir.z * hit->distance_m),
                          static_cast<float>(hit->material.reflectivity)};
      const auto r = static_cast<std::uint16_t>(ring);
      const auto* bytes = reinterpret_cast<const std::uint8_t*>(p);
      out.data.insert(out.data.end(), bytes, bytes + sizeof p);
      const auto* ring_bytes = reinterpret_cast<const std::uint8_t*>(&r);
      out.data.insert(out.data.end(), ring_bytes, ring_bytes + sizeof r);
      ++count;
    }
  }
  const char* names[5] = {"x", "y", "z", "intensity", "ring"};
  for (std::uint32_t i = 0; i < 5; ++i) {
    out.fields[i] = {const_cast<char*>(names[i]), 4 * i, static_cast<std::uint8_t>(i < 4 ? 7 : 4),
                     1};
  }
  auto& m = out.message;
  m.height = 1;
  m.width = static_cast<std::uint32_t>(count);
  zi::borrow(m.fields, out.fields, 5);
  m.point_step = 18;
  m.row_step = m.point_step * m.width;
  zi::borrow(m.data, out.data.data(), out.data.size());
  m.is_dense = true;
}

zi::Time now_stamp() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  return {static_cast<std::int32_t>(ns / 1'000'000'000),
          static_cast<std::uint32_t>(ns % 1'000'000'000)};
}

}  // namespace

TEST(ZeusCalibCapture, SavesAPairEachTimeTheBoardStandsStill) {
  const auto tool = zeus::itest::binary("zeus-calib");
  if (tool.empty()) GTEST_SKIP() << "zeus-calib not built";
  const zeus::testing::DdsDomainLease domain;
  const auto dir = zeus::itest::test_dir("ZeusCalibCapture");
  const auto out = dir / "pairs";
  zeus::itest::ChildProcess capture({tool.string(), "capture", "--out", out.string(), "--inner",
                                     "7x5", "--square", "0.1", "--count", "2", "--timeout", "120"},
                                    dir / "capture.log",
                                    {"ZEUS_DDS_DOMAIN=" + std::to_string(domain.id())});

  const dds_entity_t participant = zi::create_participant({domain.id(), {}, {}});
  const auto qos = zi::sensor_writer_qos();
  const zi::Writer<zi::Image> images(participant, zi::topics::image_raw("front"), qos.get());
  const zi::Writer<zi::PointCloud2> clouds(participant, zi::topics::point_cloud("lidar"),
                                           qos.get());
  sw::CameraRig rig;
  rig.intrinsics.width = 960;
  rig.intrinsics.height = 600;
  rig.intrinsics.fx = rig.intrinsics.fy = 700;
  rig.intrinsics.cx = 480;
  rig.intrinsics.cy = 300;
  rig.vehicle_from_camera = sw::forward_camera_mount({0, 0, 1.5});
  const sw::CameraRenderer camera(rig);

  // Moving for 3 s, still for 3 s at one place, moving again, still at another.
  struct Phase {
    double seconds, from, to;
  };
  const Phase phases[] = {{3, -0.3, 0.0}, {3, 0.0, 0.0}, {2, 0.0, -0.4}, {4, -0.4, -0.4}};
  std::uint64_t frame = 0;
  std::vector<std::size_t> files_after;  // in the output folder after each phase
  char encoding[] = "bgr8";
  char camera_frame[] = "front_optical", lidar_frame[] = "roof_lidar";
  for (const auto& phase : phases) {
    const auto start = std::chrono::steady_clock::now();
    for (;;) {
      const double t =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (t > phase.seconds) break;
      sw::Scene scene;
      scene.boards.push_back(board_at(phase.from + (phase.to - phase.from) * t / phase.seconds));
      const cv::Mat image = camera.render(scene, sw::Pose{}, frame++);
      zi::Image m{};
      m.header.stamp = now_stamp();
      m.header.frame_id = camera_frame;
      m.height = static_cast<std::uint32_t>(image.rows);
      m.width = static_cast<std::uint32_t>(image.cols);
      m.encoding = encoding;
      m.step = static_cast<std::uint32_t>(image.cols * 3);
      zi::borrow(m.data, image.data, m.step * m.height);
      images.write(m);
      CloudMessage cloud;
      render_cloud(scene, cloud);
      cloud.message.header.stamp = now_stamp();
      cloud.message.header.frame_id = lidar_frame;
      clouds.write(cloud.message);
      std::this_thread::sleep_for(100ms);
    }
    std::size_t pair_files = 0;  // images and clouds (frames.yaml beside them is not a pair)
    if (std::filesystem::exists(out)) {
      for (const auto& entry : std::filesystem::directory_iterator(out)) {
        const auto ext = entry.path().extension();
        pair_files += ext == ".png" || ext == ".pcd" ? 1 : 0;
      }
    }
    files_after.push_back(pair_files);
    if (!capture.running()) break;
  }
  const auto code = capture.exit_code(10s);
  dds_delete(participant);
  ASSERT_TRUE(code.has_value()) << capture.log();
  EXPECT_EQ(*code, 0) << capture.log();
  // Nothing while the board moved first; one pair (PNG + PCD) once it stood still, no more
  // while it moved again.
  ASSERT_GE(files_after.size(), 3u) << capture.log();
  EXPECT_EQ(files_after[0], 0u);
  EXPECT_EQ(files_after[1], 2u);
  EXPECT_EQ(files_after[2], 2u);
  for (const char* name : {"pose1", "pose2"}) {
    const cv::Mat image = cv::imread((out / (std::string(name) + ".png")).string());
    ASSERT_FALSE(image.empty()) << name << "\n" << capture.log();
    EXPECT_TRUE(zc::detect_corners(image, {7, 5, 0.1}).found) << name;
    const auto cloud = zc::load_cloud(out / (std::string(name) + ".pcd"));
    EXPECT_GT(cloud.points.size(), 1000u) << name;
    EXPECT_TRUE(cloud.has_ring()) << name;
  }
  EXPECT_FALSE(std::filesystem::exists(out / "pose3.png"));
  // The streams' frame_ids are kept for extrinsics (its result names them, zeusd's entry too).
  const auto frames = zc::read_capture_frames(out);
  EXPECT_EQ(frames.camera, "front_optical");
  EXPECT_EQ(frames.lidar, "roof_lidar");
  EXPECT_NE(capture.log().find("moving"), std::string::npos) << capture.log();
}
