// The calibration files shipped in ../shared/data/velodyne/calibration.
#include "zeus/lidar/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace zeus::lidar {
namespace {

const std::filesystem::path kCalibration =
    std::filesystem::path(ZEUS_SHARED_DATA) / "velodyne" / "calibration";

#define REQUIRE_CORPUS(path) \
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared corpus not present: " << (path)

TEST(LidarCalibration, BuiltinTablesMatchTheRosFiles) {
  REQUIRE_CORPUS(kCalibration / "VLP16db.yaml");
  for (const auto& [model, file] :
       {std::pair{Model::kVlp16, "VLP16db.yaml"}, std::pair{Model::kHdl32e, "32db.yaml"}}) {
    const Calibration builtin = builtin_calibration(model);
    const Calibration ros = load_calibration(kCalibration / file);
    ASSERT_EQ(builtin.lasers.size(), ros.lasers.size()) << file;
    for (std::size_t i = 0; i < ros.lasers.size(); ++i)
      EXPECT_NEAR(builtin.lasers[i].vert_correction_rad, ros.lasers[i].vert_correction_rad,
                  0.005 * M_PI / 180)
          << file << " laser " << i;
  }
}

TEST(LidarCalibration, SztakiXmlAndYamlAgreeOnGeometry) {
  REQUIRE_CORPUS(kCalibration / "64e_s2.1-sztaki.xml");
  const Calibration xml = load_calibration(kCalibration / "64e_s2.1-sztaki.xml");
  const Calibration yaml = load_calibration(kCalibration / "64e_s2.1-sztaki.yaml");
  ASSERT_EQ(xml.lasers.size(), 64u);
  ASSERT_EQ(yaml.lasers.size(), 64u);
  EXPECT_DOUBLE_EQ(xml.distance_resolution_m, 0.002);
  EXPECT_DOUBLE_EQ(yaml.distance_resolution_m, 0.002);
  for (std::size_t i = 0; i < 64; ++i) {
    const LaserCorrection &a = xml.lasers[i], &b = yaml.lasers[i];
    EXPECT_NEAR(a.rot_correction_rad, b.rot_correction_rad, 1e-7) << i;
    EXPECT_NEAR(a.vert_correction_rad, b.vert_correction_rad, 1e-7) << i;
    EXPECT_NEAR(a.dist_correction_m, b.dist_correction_m, 1e-7) << i;
    EXPECT_NEAR(a.dist_correction_x_m, b.dist_correction_x_m, 1e-7) << i;
    EXPECT_NEAR(a.dist_correction_y_m, b.dist_correction_y_m, 1e-7) << i;
    EXPECT_NEAR(a.vert_offset_m, b.vert_offset_m, 1e-7) << i;
    EXPECT_NEAR(a.horiz_offset_m, b.horiz_offset_m, 1e-7) << i;
    EXPECT_NEAR(a.focal_distance_m, b.focal_distance_m, 1e-7) << i;
    EXPECT_NEAR(a.focal_slope, b.focal_slope, 1e-7) << i;
    EXPECT_TRUE(a.two_pt_correction_available);
    EXPECT_TRUE(b.two_pt_correction_available);
  }
  // The ROS-generated yaml lost the default entries of minIntensity_/maxIntensity_ and shifted
  // the rest (db.xml min: 0, 30, 40, 0, 60; yaml: 30, 40, 60, ...). We read each file as
  // written; the db.xml is the authority.
  EXPECT_EQ(xml.lasers[0].min_intensity, 0);
  EXPECT_EQ(xml.lasers[1].min_intensity, 30);
  EXPECT_EQ(yaml.lasers[0].min_intensity, 30);
}

TEST(LidarCalibration, EveryShippedFileLoads) {
  REQUIRE_CORPUS(kCalibration);
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kCalibration)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".yaml" && ext != ".xml") continue;
    const Calibration c = load_calibration(entry.path());
    EXPECT_GE(c.lasers.size(), 16u) << entry.path();
    ++loaded;
  }
  EXPECT_EQ(loaded, 8);
}

}  // namespace
}  // namespace zeus::lidar
