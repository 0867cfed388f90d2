// ACFR's public VLP-16 + fisheye capture: the board is found in the whole clouds with no
// bounds, and the result agrees with ACFR's own calibration (its estimate from its 50 runs, as
// its assess step computes it: acfr_estimate.hpp).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "zeus/calibration/camera_io.hpp"
#include "zeus/calibration/dataset.hpp"
#include "zeus/calibration/extrinsics.hpp"
#include "zeus/calibration/overlay.hpp"
#include "zeus/calibration/result_io.hpp"

namespace zc = zeus::calibration;
namespace fs = std::filesystem;

TEST(AcfrCorpus, BoardFoundAutomaticallyAndResultAgreesWithAcfr) {
  const fs::path dir = fs::path(ZEUS_SHARED_DATA) / "calib" / "acfr_vlp16";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "corpus folder absent: " << dir;
  // The board as ACFR's params.yaml describes it: 7x5 inner corners, 95 mm squares, 850 mm
  // along the 7-corner direction and 610 mm along the 5-corner one.
  zc::BoardSpec board{7, 5, 0.095, 0.85, 0.61, 0.0, 0.0};
  const auto camera = zc::read_camera(dir / "camera_info.yaml");
  const auto pairs = zc::find_pairs(dir, "_full", true);
  ASSERT_EQ(pairs.size(), 20u);
  const zc::ExtrinsicsOptions options;
  auto poses = zc::load_poses(pairs, camera, board, options, {}, 2);
  const auto result = zc::calibrate_extrinsics(poses, camera, board, options);

  EXPECT_GE(result.used, 18);
  EXPECT_GE(result.segmented, 18) << "boards found by segmentation alone";
  const fs::path csv = dir / "calibration_quickstart.csv";
  const auto read = zc::read_acfr_estimate(csv);  // ACFR's own result
  ASSERT_TRUE(read.has_value()) << csv << " is not an ACFR CSV";
  const zc::AcfrEstimate& estimate = *read;
  const zc::RigidTransform acfr = zc::read_transform(csv);
  const zc::RigidTransform plain_mean = zc::transform_of_acfr(estimate.plain_mean);
  const zc::RigidTransform ours = result.camera_lidar;
  const auto camera_in_lidar = [](const zc::RigidTransform& t) { return t.inverse().translation; };
  const auto angle_deg = [](const zc::RigidTransform& a, const zc::RigidTransform& b) {
    return Eigen::AngleAxisd(a.rotation * b.rotation.transpose()).angle() * 180.0 / M_PI;
  };
  const Eigen::Vector3d axis_error = (camera_in_lidar(ours) - camera_in_lidar(acfr)).cwiseAbs();
  const double dt = axis_error.norm();
  const double dr = angle_deg(ours, acfr);
  std::cout << "camera origin in LIDAR frame: ours " << camera_in_lidar(ours).transpose()
            << ", ACFR's estimate " << camera_in_lidar(acfr).transpose() << " ("
            << estimate.kept_rows << " of " << estimate.rows << " rows)\n"
            << "difference: " << dt * 1e3 << " mm, " << dr << " deg; per axis "
            << (axis_error * 1e3).transpose() << " mm; ACFR's spread (1 sd) "
            << (estimate.spread.tail<3>() * 1e3).transpose() << " mm\n"
            << "against the plain mean of all rows: "
            << (camera_in_lidar(ours) - camera_in_lidar(plain_mean)).norm() * 1e3 << " mm, "
            << angle_deg(ours, plain_mean) << " deg\n"
            << "mean corner error " << result.mean_corner_rms_px << " px; 1-sigma "
            << result.sigma_rotation_deg().transpose() << " deg, "
            << result.sigma_translation_mm().transpose() << " mm\n";
  EXPECT_LT(dt, 0.02);
  for (int axis = 0; axis < 3; ++axis)
    EXPECT_LT(axis_error[axis], estimate.spread[3 + axis]) << "axis " << axis;
  EXPECT_LT(dr, 1.0);
  EXPECT_LT(result.mean_corner_rms_px, 1.0);
  EXPECT_TRUE(result.trustworthy);
}

// A pose whose board is missing from its cloud (ACFR's own crop of the board, pose3_target.pcd,
// taken out of pose3_full.pcd) is skipped with the reason, the others still calibrate, and its
// debug picture shows what was looked for: the board where the camera sees it (yellow) and the
// segments the search set aside (orange).
TEST(AcfrCorpus, MissedBoardIsSkippedAndItsPictureShowsWhatWasTried) {
  const fs::path dir = fs::path(ZEUS_SHARED_DATA) / "calib" / "acfr_vlp16";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "corpus folder absent: " << dir;
  zc::BoardSpec board{7, 5, 0.095, 0.85, 0.61, 0.0, 0.0};
  const auto camera = zc::read_camera(dir / "camera_info.yaml");
  const auto pairs = zc::find_pairs(dir, "_full", true);
  const zc::ExtrinsicsOptions options;
  auto poses = zc::load_poses(pairs, camera, board, options, {}, 2);
  std::size_t missed = poses.size();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (poses[i].name == "pose3") missed = i;
  }
  ASSERT_LT(missed, poses.size());
  const auto target = zc::load_cloud(dir / "pcd" / "pose3_target.pcd");
  std::set<std::tuple<float, float, float>> board_returns;
  for (const auto& p : target.points) {
    board_returns.emplace(static_cast<float>(p.x()), static_cast<float>(p.y()),
                          static_cast<float>(p.z()));
  }
  zc::Cloud without;
  const auto& full = poses[missed].cloud;
  for (std::size_t i = 0; i < full.points.size(); ++i) {
    const auto& p = full.points[i];
    if (board_returns.count(
            {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())})) {
      continue;
    }
    without.points.push_back(p);
    if (!full.intensity.empty()) without.intensity.push_back(full.intensity[i]);
    if (full.has_ring()) without.ring.push_back(full.ring[i]);
  }
  ASSERT_GT(full.points.size() - without.points.size(), 500u) << "the board's returns taken out";
  poses[missed].cloud = without;
  poses[missed].search = zc::find_board_candidates(without, board, options.search);
  const auto result = zc::calibrate_extrinsics(poses, camera, board, options);
  const auto& pose = result.poses[missed];
  EXPECT_FALSE(pose.used);
  EXPECT_NE(pose.reason.find("board not found"), std::string::npos) << pose.reason;
  EXPECT_EQ(result.used, 19);

  const cv::Mat image = cv::imread(pairs[missed].image.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  const cv::Mat picture =
      zc::draw_overlay(image, without, camera, result.camera_lidar, pose, &poses[missed].search);
  auto count = [&](const cv::Vec3b& colour) {
    int n = 0;
    for (int r = 0; r < picture.rows; ++r) {
      for (int c = 0; c < picture.cols; ++c) n += picture.at<cv::Vec3b>(r, c) == colour;
    }
    return n;
  };
  const int yellow = count({0, 255, 255}), orange = count({0, 140, 255});
  std::cout << "debug picture: " << yellow << " yellow and " << orange << " orange pixels; "
            << poses[missed].search.rejected_segments.size() << " segments set aside\n";
  EXPECT_GT(yellow, 2000) << "the camera's board outline";
  EXPECT_GT(orange, 500) << "the segments set aside";
  EXPECT_EQ(poses[missed].search.rejected_segments.size(), poses[missed].search.rejected.size());
}
