// Board specs, camera formats and cloud files: every writer is read back by its reader, and
// bad input is refused with the place named.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "zeus/calibration/board.hpp"
#include "zeus/calibration/camera_io.hpp"
#include "zeus/calibration/cloud_io.hpp"
#include "zeus/calibration/error.hpp"
#include "zeus/calibration/result_io.hpp"

namespace zc = zeus::calibration;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() {
  const fs::path dir =
      fs::temp_directory_path() /
      ("zeus_calib_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
       ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

zc::CameraModel camera(zc::DistortionModel model) {
  zc::CameraModel c;
  c.name = "front";
  c.width = 1920;
  c.height = 1208;
  c.model = model;
  c.fx = 1176.93;
  c.fy = 1177.72;
  c.cx = 962.275;
  c.cy = 612.725;
  if (model == zc::DistortionModel::plumb_bob) c.distortion = {-0.12, 0.05, 0.001, -0.0008, 0.0};
  if (model == zc::DistortionModel::rational_polynomial) {
    c.distortion = {0.3, -0.1, 0.001, -0.0008, 0.02, 0.6, -0.05, 0.01};
  }
  if (model == zc::DistortionModel::equidistant) c.distortion = {-0.054, -0.078, 0.096, -0.0515};
  return c;
}

void expect_same(const zc::CameraModel& a, const zc::CameraModel& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.model, b.model);
  EXPECT_DOUBLE_EQ(a.fx, b.fx);
  EXPECT_DOUBLE_EQ(a.fy, b.fy);
  EXPECT_DOUBLE_EQ(a.cx, b.cx);
  EXPECT_DOUBLE_EQ(a.cy, b.cy);
  ASSERT_EQ(a.distortion.size(), b.distortion.size());
  for (std::size_t i = 0; i < a.distortion.size(); ++i) {
    EXPECT_NEAR(a.distortion[i], b.distortion[i], 1e-12) << i;
  }
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const zeus::hal::ConfigError& e) {  // zc::InputError and the YAML reader's errors
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(Board, CornersAreRowMajorOnTheBoardPlane) {
  const auto corners = zc::board_corners({7, 5, 0.095});
  ASSERT_EQ(corners.size(), 35u);
  EXPECT_DOUBLE_EQ(corners[1].x, 0.095);
  EXPECT_DOUBLE_EQ(corners[7].y, 0.095);
  EXPECT_DOUBLE_EQ(corners[34].x, 6 * 0.095);
}

TEST(Board, OutlineIsCentredOnThePatternMinusItsOffset) {
  zc::BoardSpec b{7, 5, 0.1, 0.9, 0.7, 0.02, 0.0};
  b.validate();
  const auto o = b.outline();
  EXPECT_NEAR(o[0].x(), 0.3 - 0.02 - 0.45, 1e-12);
  EXPECT_NEAR(o[2].y(), 0.2 + 0.35, 1e-12);
  EXPECT_NEAR(b.diagonal(), std::hypot(0.9, 0.7), 1e-12);
}

TEST(Board, YamlRoundTripAndStrictKeys) {
  const auto dir = temp_dir();
  const zc::BoardSpec b{7, 5, 0.095, 0.85, 0.61, 0.002, 0.0};
  write(dir / "board.yaml", zc::board_to_yaml(b));
  const auto back = zc::load_board_yaml(dir / "board.yaml");
  EXPECT_EQ(back.cols, 7);
  EXPECT_EQ(back.rows, 5);
  EXPECT_DOUBLE_EQ(back.square_m, 0.095);
  EXPECT_DOUBLE_EQ(back.size_x_m, 0.85);
  EXPECT_DOUBLE_EQ(back.offset_x_m, 0.002);

  write(dir / "typo.yaml", "inner_corners: [7, 5]\nsquare_size_m: 0.095\nboard_sise_m: [1, 1]\n");
  EXPECT_NE(error_of([&] {
              zc::load_board_yaml(dir / "typo.yaml");
            }).find("typo.yaml:3:1: board_sise_m: unknown key"),
            std::string::npos);
  write(dir / "small.yaml",
        "inner_corners: [7, 5]\nsquare_size_m: 0.095\nboard_size_m: [0.61, 0.85]\n");
  EXPECT_NE(error_of([&] { zc::load_board_yaml(dir / "small.yaml"); }).find("smaller than"),
            std::string::npos);
  EXPECT_NE(error_of([] { zc::parse_count_pair("7by5", "--inner"); }).find("--inner"),
            std::string::npos);
  EXPECT_EQ(zc::parse_size_pair("0.85x0.61", "--board").second, 0.61);
}

class CameraRoundTrip
    : public ::testing::TestWithParam<std::tuple<zc::DistortionModel, zc::CameraFormat>> {};

TEST_P(CameraRoundTrip, WrittenFileReadsBackTheSameModel) {
  const auto [model, format] = GetParam();
  const auto cam = camera(model);
  const bool kalibr_cannot =
      format == zc::CameraFormat::kalibr && model == zc::DistortionModel::rational_polynomial;
  if (kalibr_cannot) {
    EXPECT_THROW(zc::write_camera(cam, format), zc::InputError);
    return;
  }
  const std::string text = zc::write_camera(cam, format);
  EXPECT_EQ(zc::detect_camera_format(text, "mem"), format) << text;
  expect_same(zc::parse_camera(text, "mem"), cam);
}

INSTANTIATE_TEST_SUITE_P(
    AllModelsAllFormats, CameraRoundTrip,
    ::testing::Combine(::testing::Values(zc::DistortionModel::plumb_bob,
                                         zc::DistortionModel::rational_polynomial,
                                         zc::DistortionModel::equidistant),
                       ::testing::Values(zc::CameraFormat::ros, zc::CameraFormat::camera_info,
                                         zc::CameraFormat::opencv, zc::CameraFormat::kalibr)));

TEST(CameraIo, ReadsCameraInfoMessageWithFisheyeName) {
  const auto cam = zc::parse_camera(
      "distortion_model: \"fisheye\"\nwidth: 1920\nheight: 1208\nD: [-0.05,-0.07,0.09,-0.05]\n"
      "K: [1176.93,0.0,962.275,0.0,1177.72,612.725,0.0,0.0,1]\n",
      "info.yaml");
  EXPECT_EQ(cam.model, zc::DistortionModel::equidistant);
  EXPECT_DOUBLE_EQ(cam.cy, 612.725);
}

TEST(CameraIo, BadFilesNameTheKey) {
  EXPECT_NE(error_of([] {
              zc::parse_camera(
                  "width: 10\nheight: 10\ndistortion_model: plumb_bob\nD: [0,0,0,0,0]\n"
                  "K: [1,0,0,0,1,0,0,0,1]\nfocal: 3\n",
                  "c.yaml");
            }).find("c.yaml:6:1: focal: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              zc::parse_camera(
                  "width: 10\nheight: 10\ndistortion_model: plumb_bob\nD: [0,0]\n"
                  "K: [1,0,0,0,1,0,0,0,1]\n",
                  "c.yaml");
            }).find("D: plumb_bob needs 5 coefficients, found 2"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              zc::parse_camera(
                  "width: 10\nheight: 10\ndistortion_model: kannala\nD: [0,0]\n"
                  "K: [1,0,0,0,1,0,0,0,1]\n",
                  "c.yaml");
            }).find("c.yaml:3:19: distortion_model"),
            std::string::npos);
  EXPECT_NE(error_of([] { zc::parse_camera("a: [1, 2\n", "c.yaml"); }).find("c.yaml:"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              zc::read_camera("/nonexistent/camera.yaml");
            }).find("/nonexistent/camera.yaml: cannot open"),
            std::string::npos);
}

TEST(CloudIo, ReadsAllThreePcdEncodingsWithRingAndIntensity) {
  const auto dir = temp_dir();
  pcl::PointCloud<pcl::PointXYZI> cloud;
  for (int i = 0; i < 100; ++i) {
    pcl::PointXYZI p;
    p.x = 1.0f + 0.01f * static_cast<float>(i);
    p.y = -2.0f;
    p.z = 0.5f * static_cast<float>(i % 7);
    p.intensity = static_cast<float>(i);
    cloud.push_back(p);
  }
  pcl::PointXYZI bad;
  bad.x = std::numeric_limits<float>::quiet_NaN();
  bad.y = bad.z = bad.intensity = 0;
  cloud.push_back(bad);
  cloud.is_dense = false;
  ASSERT_EQ(pcl::io::savePCDFileASCII((dir / "a.pcd").string(), cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinary((dir / "b.pcd").string(), cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed((dir / "c.pcd").string(), cloud), 0);
  for (const char* name : {"a.pcd", "b.pcd", "c.pcd"}) {
    const auto got = zc::load_cloud(dir / name);
    ASSERT_EQ(got.points.size(), 100u) << name;
    EXPECT_NEAR(got.points[42].x(), 1.42, 1e-6) << name;
    EXPECT_NEAR(got.points[42].z(), 0.5 * (42 % 7), 1e-6) << name;
    ASSERT_EQ(got.intensity.size(), 100u);
    EXPECT_FLOAT_EQ(got.intensity[42], 42.0f);
    EXPECT_FALSE(got.has_ring());
  }
  write(dir / "r.pcd",
        "VERSION 0.7\nFIELDS x y z intensity ring\nSIZE 4 4 4 4 2\nTYPE F F F F U\nCOUNT 1 1 1 1 "
        "1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3 4 5\n6 7 8 9 "
        "10\n");
  const auto ring = zc::load_cloud(dir / "r.pcd");
  ASSERT_TRUE(ring.has_ring());
  EXPECT_EQ(ring.ring[1], 10);
  write(dir / "junk.pcd", "this is not a pcd\n");
  EXPECT_THROW(zc::load_cloud(dir / "junk.pcd"), zc::InputError);
}

TEST(CloudIo, TextCloudsNameTheBadLine) {
  const auto c = zc::parse_text_cloud("# x y z i\n1 2 3 7\n4 5 6 8\n", "t.txt");
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_FLOAT_EQ(c.intensity[1], 8.0f);
  EXPECT_NE(error_of([] { zc::parse_text_cloud("1 2 3\n4 five 6\n", "t.txt"); }).find("t.txt:2:"),
            std::string::npos);
  EXPECT_NE(error_of([] { zc::parse_text_cloud("1 2 3\n4 5 6 7\n", "t.txt"); }).find("t.txt:2:"),
            std::string::npos);
}

// The result file names the frames it joins and carries its matrices exactly enough for zeusd:
// read back to 1e-12, the frames found again, and zeusd's entry naming them.
TEST(ResultIo, FramesAndTheZeusdEntry) {
  const fs::path dir = fs::path(ZEUS_BINARY_DIR) / "calibration_result_io";
  fs::remove_all(dir);
  fs::create_directories(dir);
  zc::RigidTransform camera_lidar;
  camera_lidar.rotation = zc::rotation_of_rpy(-1.5, 0.02, -1.6).transpose();
  camera_lidar.translation = {0.0612345678901, -0.17, 0.023};
  const fs::path file = dir / "extrinsics.yaml";
  std::ofstream(file) << zc::transform_to_yaml(camera_lidar, {"front", "velodyne"});
  const auto back = zc::read_transform(file);
  EXPECT_LT((back.rotation - camera_lidar.rotation).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((back.translation - camera_lidar.translation).cwiseAbs().maxCoeff(), 1e-12);
  const auto frames = zc::read_frames(file);
  EXPECT_EQ(frames.camera, "front");
  EXPECT_EQ(frames.lidar, "velodyne");
  const std::string entry = zc::zeusd_entry(file, frames);
  EXPECT_NE(entry.find("  - {parent: velodyne, child: front, from: \"" + file.string() + "\"}"),
            std::string::npos)
      << entry;
  EXPECT_NE(zc::zeusd_entry(file, frames, true).find("{parent: front, child: velodyne"),
            std::string::npos);
  EXPECT_THROW(zc::zeusd_entry(file, {"front", ""}), zc::InputError);
  // Without frames, nothing about them is written; capture's frames.yaml reads back.
  EXPECT_EQ(zc::transform_to_yaml(camera_lidar).find("camera_frame"), std::string::npos);
  std::ofstream(dir / "frames.yaml") << zc::capture_frames_yaml({"cam0", "top"});
  const auto captured = zc::read_capture_frames(dir);
  EXPECT_EQ(captured.camera, "cam0");
  EXPECT_EQ(captured.lidar, "top");
  EXPECT_FALSE(zc::read_capture_frames(dir / "nowhere").known());
}

// ACFR's result is its assess step's filtered mean, not the plain mean of its rows: a row far
// out in one parameter is dropped whole, each parameter then averages its values within 2
// standard deviations; one row is its own result, and a parameter that never varies is kept.
TEST(AcfrEstimate, DropsTheRowsAcfrsAssessStepDrops) {
  std::vector<zc::AcfrRow> rows;
  for (int i = 0; i < 9; ++i) {
    const double d = (i - 4) * 1e-3;
    rows.push_back({-1.7 + d, -0.02, -1.5 - d, 0.06 + d, 0.004, -0.19 + 2 * d});
  }
  rows.push_back({-1.7, -0.02, -1.5, 0.06, 0.004, -0.30});  // 11 cm off in z
  const auto e = zc::acfr_estimate(rows);
  EXPECT_EQ(e.rows, 10u);
  EXPECT_EQ(e.kept_rows, 9u);
  EXPECT_NEAR(e.value(5), -0.19, 1e-12);
  EXPECT_NEAR(e.plain_mean(5), -0.201, 1e-12);
  EXPECT_NEAR(e.value(1), -0.02, 1e-12);
  EXPECT_EQ(e.spread(1), 0.0);
  EXPECT_NEAR(e.spread(3), std::sqrt(60e-6 / 8.0), 1e-12);  // sample sd of -4..4 mm

  const auto one = zc::acfr_estimate({rows.front()});
  EXPECT_EQ(one.kept_rows, 1u);
  EXPECT_NEAR(one.value(3), rows.front()[3], 1e-15);
  EXPECT_THROW(zc::acfr_estimate({}), std::invalid_argument);

  // read_transform of the CSV is that estimate, as T_camera_lidar.
  std::string csv = "roll,pitch,yaw,x,y,z\n";
  for (const auto& r : rows)
    csv += fmt::format("{},{},{},{},{},{}\n", r[0], r[1], r[2], r[3], r[4], r[5]);
  const auto parsed = zc::parse_acfr_csv(csv, "acfr.csv");
  EXPECT_NEAR(parsed.inverse().translation.z(), -0.19, 1e-9);
  EXPECT_THROW(zc::parse_acfr_csv("roll,pitch,yaw,x,y,z\n1,2,3\n", "a.csv"), zc::InputError);
}
