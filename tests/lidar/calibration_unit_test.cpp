// Calibration parsing errors, the yaml writer, rings: no shared data needed.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "zeus/lidar/calibration.hpp"
#include "zeus/testing/error_of.hpp"

namespace zeus::lidar {
namespace {

std::string error_of(const std::function<void()>& f) {
  return testing::error_of<CalibrationError>(f, "");
}

TEST(LidarCalibration, YamlErrorsNameFileLineAndField) {
  const std::string missing =
      "lasers:\n"
      "- {laser_id: 0, vert_correction: 0.1}\n"
      "- {laser_id: 1, rot_correction: 0.0}\n";
  EXPECT_EQ(error_of([&] { parse_calibration_yaml(missing, "cal.yaml"); }),
            "cal.yaml:3:3: lasers[1].vert_correction: missing");
  const std::string not_number =
      "lasers:\n"
      "- {laser_id: 0, vert_correction: abc}\n";
  EXPECT_EQ(error_of([&] { parse_calibration_yaml(not_number, "cal.yaml"); }),
            "cal.yaml:2:34: lasers[0].vert_correction: expected a number (abc)");
  const std::string duplicate =
      "lasers:\n"
      "- {laser_id: 0, vert_correction: 0.1}\n"
      "- {laser_id: 0, vert_correction: 0.2}\n";
  EXPECT_NE(error_of([&] {
              parse_calibration_yaml(duplicate, "c.yaml");
            }).find("c.yaml:3:14: lasers[1].laser_id: used twice (0)"),
            std::string::npos);
  const std::string nan_value = "lasers:\n- {laser_id: 0, vert_correction: .nan}\n";
  EXPECT_NE(error_of([&] {
              parse_calibration_yaml(nan_value, "c.yaml");
            }).find("lasers[0].vert_correction: not a finite number (.nan)"),
            std::string::npos);
  const std::string degrees = "lasers:\n- {laser_id: 0, vert_correction: 15.0}\n";
  EXPECT_NE(error_of([&] { parse_calibration_yaml(degrees, "c.yaml"); }).find("radians"),
            std::string::npos);
  const std::string count = "num_lasers: 2\nlasers:\n- {laser_id: 0, vert_correction: 0.1}\n";
  EXPECT_NE(error_of([&] { parse_calibration_yaml(count, "c.yaml"); }).find("num_lasers"),
            std::string::npos);
  EXPECT_NE(error_of([&] { parse_calibration_yaml("lasers: [", "c.yaml"); }).find("c.yaml:1:"),
            std::string::npos);
  EXPECT_EQ(error_of([&] { parse_calibration_yaml("foo: 1", "c.yaml"); }),
            "c.yaml:1:1: lasers: missing (the list of per-laser corrections)");
  const std::string unknown = "lasers:\n- {laser_id: 0, vert_correction: 0.1, vert_corection: 0}\n";
  const std::string e = error_of([&] { parse_calibration_yaml(unknown, "c.yaml"); });
  EXPECT_EQ(e.substr(0, 9), "c.yaml:2:") << e;
  EXPECT_NE(e.find(": lasers[0].vert_corection: unknown key; allowed: "), std::string::npos) << e;
  EXPECT_NE(e.find("vert_correction"), std::string::npos) << e;  // lists the allowed keys
  EXPECT_NE(
      error_of([&] { parse_calibration_yaml("lasers: []\n", "c.yaml"); }).find("lasers: empty"),
      std::string::npos);
  EXPECT_NE(error_of([&] {
              parse_calibration_yaml("lasers: []\nextra: 1\n", "c.yaml");
            }).find("lasers: empty"),
            std::string::npos);
}

TEST(LidarCalibration, XmlErrorsNameFileLineAndField) {
  const std::string bad =
      "<DB><distLSB_>0.2</distLSB_><points_><item><px><id_>0</id_>\n"
      "<rotCorrection_>x1</rotCorrection_></px></item></points_></DB>";
  EXPECT_EQ(error_of([&] { parse_calibration_db_xml(bad, "db.xml"); }),
            "db.xml:2:1: field 'rotCorrection_' is not a number (x1)");
  EXPECT_NE(
      error_of([&] { parse_calibration_db_xml("<DB><points_>", "db.xml"); }).find("db.xml:1:"),
      std::string::npos);
  const std::string missing = "<DB><points_><item><px><id_>0</id_></px></item></points_></DB>";
  EXPECT_NE(error_of([&] { parse_calibration_db_xml(missing, "db.xml"); }).find("missing field"),
            std::string::npos);
  EXPECT_NE(error_of([&] { load_calibration("/nonexistent/cal.yaml"); }).find("cannot open"),
            std::string::npos);
}

// Values beyond int (the fuzzer's 2.6e41) are errors naming the field, never a conversion.
TEST(LidarCalibration, XmlIdOrIntensityOutOfRangeIsAnErrorNamingTheField) {
  const auto db = [](const std::string& id, const std::string& intensity) {
    return "<DB><distLSB_>0.2</distLSB_><minIntensity_><item>" + intensity +
           "</item></minIntensity_><points_><item><px><id_>" + id +
           "</id_><rotCorrection_>0</rotCorrection_><vertCorrection_>1</vertCorrection_>"
           "<distCorrection_>0</distCorrection_><vertOffsetCorrection_>0</vertOffsetCorrection_>"
           "<horizOffsetCorrection_>0</horizOffsetCorrection_></px></item></points_></DB>";
  };
  EXPECT_EQ(error_of([&] { parse_calibration_db_xml(db("0", "3"), "db.xml"); }), "");
  EXPECT_NE(error_of([&] {
              parse_calibration_db_xml(db("2.6e41", "3"), "db.xml");
            }).find("field 'id_' is not a laser index"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              parse_calibration_db_xml(db("-1", "3"), "db.xml");
            }).find("field 'id_' is not a laser index"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              parse_calibration_db_xml(db("0", "2.6e41"), "db.xml");
            }).find("field 'minIntensity_' outside 0..255 (2.6e41)"),
            std::string::npos);
}

TEST(LidarCalibration, YamlWriterRoundTrips) {
  Calibration c = builtin_calibration(Model::kVlp16);
  c.lasers[3].dist_correction_m = 1.25;
  c.lasers[3].two_pt_correction_available = true;
  c.lasers[3].focal_slope = 1.4;
  c.lasers[5].min_intensity = 20;
  const Calibration back = parse_calibration_yaml(to_yaml(c), "roundtrip");
  ASSERT_EQ(back.lasers.size(), c.lasers.size());
  for (std::size_t i = 0; i < c.lasers.size(); ++i) {
    EXPECT_DOUBLE_EQ(back.lasers[i].vert_correction_rad, c.lasers[i].vert_correction_rad);
    EXPECT_DOUBLE_EQ(back.lasers[i].dist_correction_m, c.lasers[i].dist_correction_m);
    EXPECT_EQ(back.lasers[i].two_pt_correction_available, c.lasers[i].two_pt_correction_available);
    EXPECT_DOUBLE_EQ(back.lasers[i].focal_slope, c.lasers[i].focal_slope);
    EXPECT_EQ(back.lasers[i].min_intensity, c.lasers[i].min_intensity);
  }
}

TEST(LidarCalibration, RingsAreElevationRanks) {
  const Calibration c = builtin_calibration(Model::kVlp16);
  const auto rings = c.rings();
  EXPECT_EQ(rings[0], 0);    // -15 deg
  EXPECT_EQ(rings[1], 8);    // +1 deg
  EXPECT_EQ(rings[14], 7);   // -1 deg
  EXPECT_EQ(rings[15], 15);  // +15 deg
  EXPECT_THROW(builtin_calibration(Model::kHdl64eS2), CalibrationError);
}

}  // namespace
}  // namespace zeus::lidar
