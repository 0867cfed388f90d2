// What capture decides on: steadiness of corners and clouds, the poses still missing, and the
// PCD it writes reading back the same.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "zeus/calibration/capture.hpp"

namespace zc = zeus::calibration;

namespace {

zc::Cloud sweep(double board_range) {
  zc::Cloud c;
  for (int ring = 0; ring < 16; ++ring) {
    for (int step = 0; step < 600; ++step) {
      const double az = (-60 + 0.2 * step) * M_PI / 180, el = (-15 + 2 * ring) * M_PI / 180;
      const bool board = std::abs(az) < 0.1 && std::abs(el) < 0.1;
      const double r = board ? board_range : 10.0;
      c.points.emplace_back(r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az),
                            r * std::sin(el));
      c.ring.push_back(static_cast<std::uint16_t>(ring));
      c.intensity.push_back(static_cast<float>(step % 100));
    }
  }
  return c;
}

zc::CameraBoard board(double x, double z, double nx, double ny) {
  zc::CameraBoard b;
  b.centre = {x, 0, z};
  b.normal = Eigen::Vector3d(nx, ny, 1).normalized();
  return b;
}

}  // namespace

TEST(Capture, CornersAgreeOnlyWhenEveryCornerStayed) {
  const std::vector<cv::Point2d> a = {{10, 10}, {20, 10}};
  EXPECT_TRUE(zc::corners_agree(a, {{10.5, 10}, {20, 10.5}}, 1.0));
  EXPECT_FALSE(zc::corners_agree(a, {{10, 10}, {22, 10}}, 1.0));
  EXPECT_FALSE(zc::corners_agree(a, {{10, 10}}, 1.0));
  EXPECT_FALSE(zc::corners_agree({}, {}, 1.0));
}

TEST(Capture, CloudsAgreeUnlessTheBoardMoved) {
  std::string why;
  EXPECT_TRUE(zc::clouds_agree(sweep(3.0), sweep(3.0), 0.03, 20, why)) << why;
  EXPECT_TRUE(zc::clouds_agree(sweep(3.0), sweep(3.01), 0.03, 20, why)) << why;
  EXPECT_FALSE(zc::clouds_agree(sweep(3.0), sweep(3.2), 0.03, 20, why));
  EXPECT_NE(why.find("cells changed"), std::string::npos) << why;
  zc::Cloud no_rings = sweep(3.0);
  no_rings.ring.clear();
  zc::Cloud moved = sweep(3.2);
  moved.ring.clear();
  EXPECT_FALSE(zc::clouds_agree(no_rings, moved, 0.03, 20, why));
}

TEST(Capture, MissingPosesNameWhatToAdd) {
  EXPECT_EQ(zc::missing_poses({}).size(), 1u);
  const auto one = zc::missing_poses({board(0, 2, 0, 0)});
  EXPECT_EQ(one.size(), 5u);  // near/far, left, right, both turns
  const auto all =
      zc::missing_poses({board(-0.5, 2, 0.4, 0.4), board(0.5, 2, -0.4, -0.4), board(0, 4, 0, 0)});
  EXPECT_TRUE(all.empty()) << all.front();
}

TEST(Capture, SavedPairReadsBack) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "zeus_capture_logic";
  const zc::Cloud c = sweep(3.0);
  zc::save_pair(dir, "pose1", cv::Mat(20, 30, CV_8UC3, cv::Scalar(10, 20, 30)), c);
  const zc::Cloud back = zc::load_cloud(dir / "pose1.pcd");
  ASSERT_EQ(back.points.size(), c.points.size());
  EXPECT_NEAR((back.points[123] - c.points[123]).norm(), 0.0, 1e-5);
  EXPECT_EQ(back.ring[4000], c.ring[4000]);
  EXPECT_EQ(back.intensity[77], c.intensity[77]);
  EXPECT_TRUE(std::filesystem::exists(dir / "pose1.png"));
}
