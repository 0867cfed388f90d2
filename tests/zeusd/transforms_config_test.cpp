// zeusd's `transforms:`: numbers and zeus-calib files read into the tree zeusd publishes, and
// every bad entry a ConfigError at its file:line:col and key.
#include "zeus/daemon/transforms_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "zeus/daemon/config.hpp"

namespace zeus::daemon {
namespace {

const std::filesystem::path kDir = std::filesystem::path(ZEUS_BINARY_DIR) / "transforms_config";

std::string error_of(const std::string& yaml, const std::filesystem::path& source) {
  try {
    parse_config(yaml, source);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

// "file:L:C: " where `needle` starts on line `line` (1-based) of `yaml`.
std::string place(const std::string& yaml, const std::filesystem::path& file, int line,
                  const std::string& needle) {
  std::istringstream in(yaml);
  std::string text;
  for (int i = 0; i < line; ++i) std::getline(in, text);
  const auto column = text.find(needle);
  EXPECT_NE(column, std::string::npos) << needle << " not on line " << line << ": " << text;
  return file.string() + ":" + std::to_string(line) + ":" + std::to_string(column + 1) + ": ";
}

void write(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

// As zeus-calib writes it: the LIDAR 6 cm right of, 17 cm below the camera, looking forward.
constexpr const char* kExtrinsics = R"(# zeus-calib test extrinsics
camera_frame: front
lidar_frame: velodyne
T_camera_lidar:
  - [0.0, -1.0, 0.0, 0.06]
  - [0.0, 0.0, -1.0, 0.17]
  - [1.0, 0.0, 0.0, -0.02]
  - [0.0, 0.0, 0.0, 1.0]
T_lidar_camera:
  - [0.0, 0.0, 1.0, 0.02]
  - [-1.0, 0.0, 0.0, 0.06]
  - [0.0, -1.0, 0.0, 0.17]
  - [0.0, 0.0, 0.0, 1.0]
trustworthy: true
poses_used: 20
)";

TEST(TransformsConfig, ReadsNumbersAndPicksTheFilesMatrixByItsFrames) {
  const auto source = kDir / "reads" / "zeusd.yaml";
  write(kDir / "reads" / "calib" / "extrinsics.yaml", kExtrinsics);
  const DaemonConfig c = parse_config(R"(vehicle: {profile: a.yaml}
transforms:
  - {parent: base_link, child: velodyne, translation_m: [1.2, 0, 1.9], rotation_xyzw: [0, 0, 0.7071, 0.7071]}
  - {parent: velodyne, child: front, from: calib/extrinsics.yaml}
)",
                                      source);
  ASSERT_EQ(c.transforms.size(), 2u);
  const auto& mount = c.transforms[0];
  EXPECT_EQ(mount.parent, "base_link");
  EXPECT_EQ(mount.child, "velodyne");
  EXPECT_EQ(mount.transform.translation_m, (std::array<double, 3>{1.2, 0, 1.9}));
  // A hand-typed quaternion within the tolerance is normalised.
  EXPECT_NEAR(mount.transform.rotation_xyzw[2], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(mount.transform.rotation_xyzw[3], std::sqrt(0.5), 1e-12);
  // Parent LIDAR, child camera: T_lidar_camera, the camera's origin in the LIDAR frame.
  const auto lidar_camera = c.transforms[1].transform.matrix();
  EXPECT_NEAR(lidar_camera[0][3], 0.02, 1e-12);
  EXPECT_NEAR(lidar_camera[1][3], 0.06, 1e-12);
  EXPECT_NEAR(lidar_camera[2][3], 0.17, 1e-12);
  EXPECT_NEAR(lidar_camera[0][2], 1.0, 1e-12);  // the camera's z (forward) is the LIDAR's x
  EXPECT_NEAR(lidar_camera[1][0], -1.0, 1e-12);
  // Parent camera, child LIDAR: T_camera_lidar as the file holds it.
  const DaemonConfig other = parse_config(R"(vehicle: {profile: a.yaml}
transforms: [{parent: front, child: velodyne, from: calib/extrinsics.yaml}]
)",
                                          source);
  ASSERT_EQ(other.transforms.size(), 1u);
  const auto camera_lidar = other.transforms[0].transform.matrix();
  EXPECT_NEAR(camera_lidar[0][3], 0.06, 1e-12);
  EXPECT_NEAR(camera_lidar[1][3], 0.17, 1e-12);
  EXPECT_NEAR(camera_lidar[2][3], -0.02, 1e-12);
  EXPECT_NEAR(camera_lidar[0][1], -1.0, 1e-12);
}

TEST(TransformsConfig, AFromEntryNotNamingTheFilesFramesIsRefused) {
  const auto source = kDir / "mismatch" / "zeusd.yaml";
  write(kDir / "mismatch" / "extrinsics.yaml", kExtrinsics);
  const std::string yaml = R"(vehicle: {profile: a.yaml}
transforms:
  - {parent: base_link, child: front, from: extrinsics.yaml}
)";
  EXPECT_EQ(error_of(yaml, source),
            place(yaml, source, 3, "extrinsics.yaml") +
                "transforms[0].from: " + (kDir / "mismatch" / "extrinsics.yaml").string() +
                " calibrates camera frame 'front' and LIDAR frame 'velodyne', but this entry is "
                "parent 'base_link', child 'front': name those two frames, in either order "
                "(extrinsics.yaml)");
}

TEST(TransformsConfig, AFileWithoutFramesOrWithAnEditedInverseIsRefusedAtItsPlace) {
  const auto dir = kDir / "file";
  std::string no_frames = kExtrinsics;
  no_frames.replace(no_frames.find("camera_frame: front\n"), 20, "");
  write(dir / "no_frames.yaml", no_frames);
  std::string edited = kExtrinsics;
  edited.replace(edited.find("[0.0, 0.0, 1.0, 0.02]"), 21, "[0.0, 0.0, 1.0, 0.03]");
  write(dir / "edited.yaml", edited);
  const auto e1 = error_of(
      "vehicle: {profile: a.yaml}\ntransforms: [{parent: velodyne, child: front, from: "
      "no_frames.yaml}]\n",
      dir / "zeusd.yaml");
  EXPECT_NE(e1.find((dir / "no_frames.yaml").string() + ":2:1: camera_frame: missing: the file "
                                                        "does not name its frames"),
            std::string::npos)
      << e1;
  const auto e2 = error_of(
      "vehicle: {profile: a.yaml}\ntransforms: [{parent: velodyne, child: front, from: "
      "edited.yaml}]\n",
      dir / "zeusd.yaml");
  EXPECT_NE(e2.find((dir / "edited.yaml").string() +
                    ":10:3: T_lidar_camera: is not the inverse of T_camera_lidar"),
            std::string::npos)
      << e2;
  const std::string missing =
      "vehicle: {profile: a.yaml}\ntransforms: [{parent: velodyne, child: front, from: "
      "missing.yaml}]\n";
  EXPECT_EQ(error_of(missing, dir / "zeusd.yaml"),
            place(missing, dir / "zeusd.yaml", 2, "missing.yaml") +
                "transforms[0].from: not a readable file (missing.yaml)");
}

struct BadEntry {
  std::string entry;   // one line under transforms:, after "  - "
  std::string needle;  // where the error points on that line
  std::string key;     // the key it names
  std::string problem;
};

TEST(TransformsConfig, EveryBadEntryIsNamedWithFileLineColumnAndKey) {
  const auto source = kDir / "bad" / "zeusd.yaml";
  const std::string good =
      "{parent: base_link, child: lidar, translation_m: [1, 0, 2], rotation_xyzw: [0, 0, 0, 1]}";
  const BadEntry cases[] = {
      {"{parent: a, child: b, translation_m: [0, 0, 0], rotation_xyzw: [0, 0, 0, 1], "
       "scale: 2}",
       "scale", "transforms[1].scale", "unknown key; allowed: "},
      {"{parent: a, child: b, translation_m: [0, .inf, 0], rotation_xyzw: [0, 0, 0, 1]}", ".inf",
       "transforms[1].translation_m[1]", "not a finite number (.inf)"},
      {"{parent: a, child: b, translation_m: [0, 0, 0], rotation_xyzw: [0, 0, 0.5, 0.5]}",
       "[0, 0, 0.5", "transforms[1].rotation_xyzw",
       "not a unit quaternion (norm 0.707107, more than 0.0001 from 1; the order is x, y, z, w) "
       "([0, 0, 0.5, 0.5])"},
      {"{parent: a, child: b, translation_m: [0, 0], rotation_xyzw: [0, 0, 0, 1]}", "[0, 0]",
       "transforms[1].translation_m", "expected a list of 3 numbers ([0, 0])"},
      {"{parent: lidar, child: lidar, translation_m: [0, 0, 0], rotation_xyzw: [0, 0, 0, 1]}",
       "lidar, t", "transforms[1].child", "frame 'lidar' is its own parent (lidar)"},
      {"{parent: map, child: lidar, translation_m: [0, 0, 0], rotation_xyzw: [0, 0, 0, 1]}",
       "lidar, t", "transforms[1].child",
       "frame 'lidar' has a parent already ('base_link'); a frame has one parent (lidar)"},
      {"{parent: lidar, child: base_link, translation_m: [0, 0, 0], rotation_xyzw: [0, 0, 0, 1]}",
       "base_link, t", "transforms[1].child",
       "a cycle (child -> parent): base_link -> lidar -> base_link (base_link)"},
      {"{parent: /base_link, child: b, translation_m: [0, 0, 0], rotation_xyzw: [0, 0, 0, 1]}",
       "/base_link", "transforms[1].parent",
       "not a frame name (letters, digits, _ . / -, no leading /) (/base_link)"},
      {"{parent: a, child: b, rotation_xyzw: [0, 0, 0, 1]}", "{parent",
       "transforms[1].translation_m", "missing ([x, y, z] in metres, or 'from')"},
      {"{parent: a, child: b, translation_m: [0, 0, 0], from: x.yaml}", "[0, 0, 0]",
       "transforms[1].translation_m",
       "given together with 'from': take the transform from the file or give it here ([0, 0, "
       "0])"},
  };
  for (const BadEntry& c : cases) {
    const std::string yaml =
        "vehicle: {profile: a.yaml}\ntransforms:\n  - " + good + "\n  - " + c.entry + "\n";
    const std::string e = error_of(yaml, source);
    // The whole sentence (an unknown key's list of allowed keys is left to its own test).
    const std::string want = place(yaml, source, 4, c.needle) + c.key + ": " + c.problem;
    EXPECT_EQ(e.substr(0, want.size()), want) << c.entry << "\n" << e;
  }
}

// The drivers' frames against the tree: a driver frame no transform names is unplaced (once,
// however many drivers stamp it); a leaf no driver stamps is unpublished; inner frames
// (base_link, a LIDAR that holds a camera) are neither; no tree, nothing to compare.
TEST(TransformsConfig, FrameMismatchesNameTheUnplacedDriversAndTheLeavesNoDriverStamps) {
  const auto t = [](std::string parent, std::string child) {
    return interface::StaticTransform {
      std::move(parent), std::move(child), {}
    };
  };
  const std::vector<interface::StaticTransform> tree{
      t("base_link", "velodyne"), t("velodyne", "front"), t("base_link", "gnss_antena")};
  const FrameMismatches m =
      frame_mismatches(tree, {"gnss", "velodyne", "front", "gnss", "rear_camera"});
  EXPECT_EQ(m.unplaced, (std::vector<std::string>{"gnss", "rear_camera"}));
  EXPECT_EQ(m.unpublished, (std::vector<std::string>{"gnss_antena"}));

  const FrameMismatches agreed =
      frame_mismatches({t("base_link", "velodyne"), t("velodyne", "front")}, {"velodyne", "front"});
  EXPECT_TRUE(agreed.unplaced.empty());
  EXPECT_TRUE(agreed.unpublished.empty());

  const FrameMismatches none = frame_mismatches({}, {"gnss", "velodyne"});
  EXPECT_TRUE(none.unplaced.empty());
  EXPECT_TRUE(none.unpublished.empty());
}

}  // namespace
}  // namespace zeus::daemon
