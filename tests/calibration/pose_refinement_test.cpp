// Board pose refinement against OpenCV's own projection: synthesize corners from a known pose,
// perturb, and check the Ceres fit returns to it (and agrees with cv::solvePnP).
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <random>

#include "zeus/calibration/board.hpp"
#include "zeus/calibration/pose_refinement.hpp"

namespace zc = zeus::calibration;

namespace {

zc::PinholeCamera test_camera() {
  zc::PinholeCamera cam;
  cam.camera_matrix = cv::Matx33d(1200, 0, 960, 0, 1190, 604, 0, 0, 1);
  cam.distortion = {-0.12, 0.05, 0.001, -0.0008, 0.0};
  return cam;
}

std::vector<cv::Point2d> project(const zc::PinholeCamera& cam,
                                 const std::vector<cv::Point3d>& corners,
                                 const zc::BoardPose& pose) {
  std::vector<cv::Point2d> px;
  cv::projectPoints(corners, pose.rvec, pose.tvec, cam.camera_matrix, cam.distortion, px);
  return px;
}

}  // namespace

TEST(Board, CornersAreRowMajorOnTheBoardPlane) {
  const auto corners = zc::board_corners({7, 5, 0.095});
  ASSERT_EQ(corners.size(), 35u);
  EXPECT_DOUBLE_EQ(corners[1].x, 0.095);
  EXPECT_DOUBLE_EQ(corners[7].y, 0.095);
  EXPECT_DOUBLE_EQ(corners[34].x, 6 * 0.095);
  EXPECT_DOUBLE_EQ(corners[34].z, 0.0);
}

TEST(PoseRefinement, RecoversKnownPoseFromPerturbedStart) {
  const auto cam = test_camera();
  const auto corners = zc::board_corners({7, 5, 0.095});
  const zc::BoardPose truth{{0.2, -0.3, 0.1}, {-0.25, -0.15, 2.4}};
  auto observed = project(cam, corners, truth);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.2);
  for (auto& p : observed) p += cv::Point2d(noise(rng), noise(rng));

  const zc::BoardPose start{{0.1, -0.2, 0.0}, {0.0, 0.0, 2.0}};
  const auto fit = zc::refine_board_pose(cam, corners, observed, start);
  EXPECT_TRUE(fit.converged);
  EXPECT_LT(fit.rms_px, 0.3);
  EXPECT_NEAR(fit.pose.tvec[2], truth.tvec[2], 0.01);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(fit.pose.rvec[i], truth.rvec[i], 0.01);

  cv::Vec3d rvec, tvec;
  ASSERT_TRUE(cv::solvePnP(corners, observed, cam.camera_matrix, cam.distortion, rvec, tvec));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(fit.pose.tvec[i], tvec[i], 1e-3);
}

TEST(PoseRefinement, RejectsMismatchedObservations) {
  const auto cam = test_camera();
  const auto corners = zc::board_corners({7, 5, 0.095});
  const std::vector<cv::Point2d> too_few(3);
  const auto fit = zc::refine_board_pose(cam, corners, too_few, {});
  EXPECT_FALSE(fit.converged);
  EXPECT_TRUE(std::isinf(fit.rms_px));
}
