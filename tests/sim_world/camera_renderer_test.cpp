// Camera rendering against analytic values: a known 3D point through each distortion model
// lands on the pixel the model's formula gives; a rendered checkerboard's corners are found by
// cv::findChessboardCorners where they project; solids and lamps show in their colours.
#include "zeus/sim_world/camera_renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "zeus/sim_world/world.hpp"

namespace zeus::sim_world {
namespace {

CameraIntrinsics intrinsics(DistortionModel model, std::vector<double> d) {
  CameraIntrinsics in;
  in.fx = 910;
  in.fy = 905;
  in.cx = 641.5;
  in.cy = 358.25;
  in.model = model;
  in.distortion = std::move(d);
  return in;
}

TEST(SimWorldCamera, KnownPointThroughEachDistortionModel) {
  const Vec3 p{0.8, -0.45, 3.0};
  const double a = p.x / p.z, b = p.y / p.z, r2 = a * a + b * b;
  {
    const double k1 = -0.28, k2 = 0.09, p1 = 0.001, p2 = -0.0015, k3 = -0.01;
    const double radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
    const double x = a * radial + 2 * p1 * a * b + p2 * (r2 + 2 * a * a);
    const double y = b * radial + p1 * (r2 + 2 * b * b) + 2 * p2 * a * b;
    const auto px =
        project(intrinsics(DistortionModel::kPlumbBob, {k1, k2, p1, p2, k3}), {p}).at(0);
    EXPECT_NEAR(px.x, 910 * x + 641.5, 1e-6);
    EXPECT_NEAR(px.y, 905 * y + 358.25, 1e-6);
  }
  {
    const double k1 = 0.5, k2 = -0.1, p1 = 0.0005, p2 = 0.0007, k3 = 0.02, k4 = 0.8, k5 = 0.05,
                 k6 = 0.01;
    const double radial = (1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2) /
                          (1 + k4 * r2 + k5 * r2 * r2 + k6 * r2 * r2 * r2);
    const double x = a * radial + 2 * p1 * a * b + p2 * (r2 + 2 * a * a);
    const double y = b * radial + p1 * (r2 + 2 * b * b) + 2 * p2 * a * b;
    const auto px =
        project(intrinsics(DistortionModel::kRational, {k1, k2, p1, p2, k3, k4, k5, k6}), {p})
            .at(0);
    EXPECT_NEAR(px.x, 910 * x + 641.5, 1e-6);
    EXPECT_NEAR(px.y, 905 * y + 358.25, 1e-6);
  }
  {
    const double k1 = -0.02, k2 = 0.004, k3 = -0.001, k4 = 0.0002;
    const double r = std::sqrt(r2), t = std::atan(r);
    const double td =
        t * (1 + k1 * t * t + k2 * std::pow(t, 4) + k3 * std::pow(t, 6) + k4 * std::pow(t, 8));
    const auto px = project(intrinsics(DistortionModel::kFisheye, {k1, k2, k3, k4}), {p}).at(0);
    EXPECT_NEAR(px.x, 910 * (td / r) * a + 641.5, 1e-6);
    EXPECT_NEAR(px.y, 905 * (td / r) * b + 358.25, 1e-6);
  }
}

// A board 3 m ahead of a forward camera 1.5 m up, pattern centred on the optical axis.
Checkerboard board_ahead() {
  Checkerboard b;
  b.columns = 9;
  b.rows = 7;
  b.square_m = 0.1;
  b.margin_m = 0.08;
  b.pose = forward_camera_mount({3.0, 0.45, 1.5 + 0.35});
  return b;
}

void expect_corners_where_projected(const CameraIntrinsics& in) {
  CameraRig rig;
  rig.intrinsics = in;
  rig.vehicle_from_camera = forward_camera_mount({0, 0, 1.5});
  rig.noise_sigma = 2.0;
  const CameraRenderer renderer(rig);
  Scene scene;
  const Checkerboard board = board_ahead();
  scene.boards.push_back(board);
  const cv::Mat image = renderer.render(scene, Pose{}, 7);
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point2f> found;
  ASSERT_TRUE(cv::findChessboardCorners(grey, {8, 6}, found));
  cv::cornerSubPix(grey, found, {5, 5}, {-1, -1},
                   {cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 40, 0.01});
  std::vector<Vec3> in_camera;
  const Pose camera_from_world = rig.vehicle_from_camera.inverse();
  for (const Vec3& c : board.inner_corners()) in_camera.push_back(camera_from_world.apply(c));
  const std::vector<cv::Point2d> expected = project(in, in_camera);
  ASSERT_EQ(found.size(), expected.size());
  double sum_dx = 0, sum_dy = 0;
  for (const cv::Point2f& f : found) {
    double nearest = 1e9, ndx = 0, ndy = 0;
    for (const cv::Point2d& e : expected) {
      const double dist = std::hypot(f.x - e.x, f.y - e.y);
      if (dist < nearest) {
        nearest = dist;
        ndx = f.x - e.x;
        ndy = f.y - e.y;
      }
    }
    sum_dx += ndx;
    sum_dy += ndy;
    EXPECT_LT(nearest, 0.5) << "corner at " << f.x << ", " << f.y;
  }
  // No bias: the rendering puts edges where the model projects them.
  EXPECT_LT(std::fabs(sum_dx / double(found.size())), 0.1);
  EXPECT_LT(std::fabs(sum_dy / double(found.size())), 0.1);
}

TEST(SimWorldCamera, CheckerboardCornersAreFoundWhereTheyProjectPlumbBob) {
  expect_corners_where_projected(
      intrinsics(DistortionModel::kPlumbBob, {-0.25, 0.07, 0.0005, -0.0008, 0}));
}
TEST(SimWorldCamera, CheckerboardCornersAreFoundWhereTheyProjectRational) {
  expect_corners_where_projected(
      intrinsics(DistortionModel::kRational, {0.4, -0.05, 0, 0, 0.01, 0.7, 0.02, 0.005}));
}
TEST(SimWorldCamera, CheckerboardCornersAreFoundWhereTheyProjectFisheye) {
  CameraIntrinsics in = intrinsics(DistortionModel::kFisheye, {-0.03, 0.005, 0, 0});
  in.fx = in.fy = 500;
  expect_corners_where_projected(in);
}

TEST(SimWorldCamera, BoxesAndLitLampsShowInTheirColoursWhereTheyProject) {
  CameraRig rig;
  rig.intrinsics = intrinsics(DistortionModel::kPlumbBob, {-0.1, 0.01});
  rig.vehicle_from_camera = forward_camera_mount({0, 0, 1.5});
  rig.noise_sigma = 0;
  const CameraRenderer renderer(rig);
  Scene scene;
  Box red;
  red.pose = Pose::from_xyz_rpy({12, 2, 1}, 0, 0, 0);
  red.half_extent = {0.5, 0.5, 1};
  red.material = materials::kLampRed;
  scene.boxes.push_back(red);
  Box green = red;
  green.pose.t = {20, -3, 1};
  green.material = materials::kLampGreen;
  scene.boxes.push_back(green);
  const cv::Mat image = renderer.render(scene, Pose{}, 0);
  const Pose camera_from_world = rig.vehicle_from_camera.inverse();
  // The centre of each box's near face.
  const auto px = project(
      rig.intrinsics, {camera_from_world.apply({11.5, 2, 1}),
                       camera_from_world.apply({19.5, -3, 1}), camera_from_world.apply({8, 0, 0})});
  const cv::Vec3b r = image.at<cv::Vec3b>(cv::Point(px[0])),
                  g = image.at<cv::Vec3b>(cv::Point(px[1]));
  EXPECT_GT(r[2], 100);  // shaded: the faces towards the camera are not sunlit
  EXPECT_GT(r[2], 4 * r[1]);
  EXPECT_GT(g[1], 100);
  EXPECT_GT(g[1], 2 * g[2]);
  const cv::Vec3b road = image.at<cv::Vec3b>(cv::Point(px[2]));
  EXPECT_EQ(road, (cv::Vec3b{60, 60, 62}));                            // asphalt, unshaded
  EXPECT_EQ(image.at<cv::Vec3b>(0, 640), (cv::Vec3b{235, 206, 170}));  // sky
}

// A 320x240 camera looking ahead from 1.5 m: small enough for per-pixel statistics.
CameraRig small_forward_rig() {
  CameraRig rig;
  rig.intrinsics.width = 320;
  rig.intrinsics.height = 240;
  rig.intrinsics.cx = 160;
  rig.intrinsics.cy = 120;
  rig.vehicle_from_camera = forward_camera_mount({0, 0, 1.5});
  return rig;
}

TEST(SimWorldCamera, NoiseIsSeededPerFrame) {
  CameraRig rig = small_forward_rig();
  const CameraRenderer renderer(rig);
  const Scene scene;
  const cv::Mat a = renderer.render(scene, Pose{}, 1), b = renderer.render(scene, Pose{}, 1),
                c = renderer.render(scene, Pose{}, 2);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0);
  cv::Scalar mean, sd;
  cv::Mat diff;
  cv::absdiff(a, c, diff);
  EXPECT_GT(cv::mean(diff)[0], 1.0);  // sigma 2 per frame: mean |a - c| = 2 * 2 / sqrt(pi)
}

// The noise a frame carries (the frame minus the same view without noise): zero mean, the
// rig's sigma, no correlation between neighbouring pixels or between consecutive frames.
TEST(SimWorldCamera, NoiseHasTheRigsSigmaAndNoCorrelation) {
  CameraRig rig = small_forward_rig();
  rig.noise_sigma = 3.0;
  const CameraRenderer noisy(rig);
  rig.noise_sigma = 0;
  const CameraRenderer clean(rig);
  const Scene scene;
  cv::Mat base;
  clean.render(scene, Pose{}, 0).convertTo(base, CV_32FC3);
  const auto noise_of = [&](std::uint64_t frame) {
    cv::Mat n;
    noisy.render(scene, Pose{}, frame).convertTo(n, CV_32FC3);
    return cv::Mat(n - base).reshape(1);  // one channel, 3 values per pixel in a row
  };
  const auto correlation = [](const cv::Mat& x, const cv::Mat& y) {
    cv::Scalar mx, sx, my, sy;
    cv::meanStdDev(x, mx, sx);
    cv::meanStdDev(y, my, sy);
    return (cv::mean(x.mul(y))[0] - mx[0] * my[0]) / (sx[0] * sy[0]);
  };
  const cv::Mat a = noise_of(5), b = noise_of(6);
  cv::Scalar mean, sd;
  cv::meanStdDev(a, mean, sd);
  EXPECT_NEAR(mean[0], 0.0, 0.03);
  EXPECT_NEAR(sd[0], std::sqrt(9.0 + 1.0 / 12), 0.05);  // sigma 3, rounded to whole levels
  const int w = a.cols;
  // The same channel of horizontally and vertically adjacent pixels, and the same pixel in the
  // next frame.
  EXPECT_LT(std::fabs(correlation(a.colRange(0, w - 3), a.colRange(3, w))), 0.02);
  EXPECT_LT(std::fabs(correlation(a.rowRange(0, a.rows - 1), a.rowRange(1, a.rows))), 0.02);
  EXPECT_LT(std::fabs(correlation(a, b)), 0.02);
}

}  // namespace
}  // namespace zeus::sim_world
