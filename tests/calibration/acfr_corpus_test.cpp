// ACFR's public VLP-16 + fisheye capture: the board is found in the whole clouds with no
// bounds, and the result agrees with ACFR's own calibration (the mean of its 50 runs).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>

#include "zeus/calibration/camera_io.hpp"
#include "zeus/calibration/dataset.hpp"
#include "zeus/calibration/extrinsics.hpp"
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
  const zc::RigidTransform acfr =
      zc::read_transform(dir / "calibration_quickstart.csv");  // mean of ACFR's rows
  const zc::RigidTransform ours = result.camera_lidar;
  const double dt = (ours.inverse().translation - acfr.inverse().translation).norm();
  const double dr =
      Eigen::AngleAxisd(ours.rotation * acfr.rotation.transpose()).angle() * 180.0 / M_PI;
  std::cout << "camera origin in LIDAR frame: ours " << ours.inverse().translation.transpose()
            << ", ACFR " << acfr.inverse().translation.transpose() << "\n"
            << "difference: " << dt * 1e3 << " mm, " << dr << " deg; mean corner error "
            << result.mean_corner_rms_px << " px; 1-sigma "
            << result.sigma_rotation_deg().transpose() << " deg, "
            << result.sigma_translation_mm().transpose() << " mm\n";
  EXPECT_LT(dt, 0.02);
  EXPECT_LT(dr, 1.0);
  EXPECT_LT(result.mean_corner_rms_px, 1.0);
  EXPECT_TRUE(result.trustworthy);
}
