// The static transforms' math and rules: lookups compose chains and invert them (checked
// against 4x4 matrices multiplied by zeus/testing/matrix4.hpp, not through the code under
// test), the tree rules name the entry at fault, and the wire form carries every transform
// unchanged.
#include "zeus/interface/transforms.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "zeus/testing/matrix4.hpp"

namespace zeus::interface {
namespace {

using Matrix = zeus::testing::Matrix4;
using zeus::testing::max_difference;
using zeus::testing::multiply;

// A rigid transform's inverse [R^T, -R^T t].
Matrix invert(const Matrix& m) {
  Matrix out{};
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) out[i][j] = m[j][i];
    for (std::size_t k = 0; k < 3; ++k) out[i][3] -= m[k][i] * m[k][3];
  }
  out[3] = {0, 0, 0, 1};
  return out;
}

// Rotation about z by `yaw`, then x by `roll` (R = Rz * Rx), and a translation.
Matrix pose(double roll, double yaw, double x, double y, double z) {
  const double cr = std::cos(roll), sr = std::sin(roll), cy = std::cos(yaw), sy = std::sin(yaw);
  return {{{cy, -sy * cr, sy * sr, x}, {sy, cy * cr, -cy * sr, y}, {0, sr, cr, z}, {0, 0, 0, 1}}};
}

StaticTransform edge(std::string parent, std::string child, const Matrix& m) {
  return {std::move(parent), std::move(child), Transform::from_matrix(m)};
}

TEST(Transforms, MatrixAndQuaternionAgree) {
  const Matrix m = pose(-1.57, -1.49, 0.06, 0.01, -0.17);
  const Transform t = Transform::from_matrix(m);
  EXPECT_LT(max_difference(t.matrix(), m), 1e-12);
  const auto& q = t.rotation_xyzw;
  EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-12);
  // A point through the transform equals the matrix product.
  const auto p = t.apply({1.0, 2.0, 3.0});
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(p[i], m[i][0] * 1 + m[i][1] * 2 + m[i][2] * 3 + m[i][3], 1e-12);
  EXPECT_LT(max_difference(t.inverse().matrix(), invert(m)), 1e-12);
}

TEST(Transforms, FromMatrixRefusesWhatIsNoRotation) {
  Matrix scaled = pose(0.2, 0.3, 0, 0, 0);
  scaled[1][1] *= 1.01;
  EXPECT_THROW(Transform::from_matrix(scaled), std::invalid_argument);
  Matrix mirrored = pose(0, 0, 0, 0, 0);
  mirrored[2][2] = -1;
  EXPECT_THROW(Transform::from_matrix(mirrored), std::invalid_argument);
  Matrix projective = pose(0, 0, 1, 2, 3);
  projective[3][0] = 0.5;
  EXPECT_THROW(Transform::from_matrix(projective), std::invalid_argument);
}

TEST(Transforms, LookupComposesChainsAndInvertsThem) {
  const Matrix base_lidar = pose(0.0, 0.1, 1.2, 0.0, 1.9);
  const Matrix lidar_camera = pose(-1.6, -1.5, 0.06, 0.01, -0.17);
  const Matrix base_gnss = pose(0.0, 0.0, -0.5, 0.3, 1.6);
  const TransformTree tree({edge("base_link", "lidar", base_lidar),
                            edge("lidar", "front", lidar_camera),
                            edge("base_link", "gnss", base_gnss)});
  const auto check = [&](std::string_view target, std::string_view source, const Matrix& want) {
    const auto got = tree.lookup(target, source);
    ASSERT_TRUE(got.has_value()) << target << " <- " << source;
    EXPECT_LT(max_difference(got->matrix(), want), 1e-12) << target << " <- " << source;
  };
  check("base_link", "lidar", base_lidar);                                  // one edge
  check("lidar", "base_link", invert(base_lidar));                          // inverted
  check("base_link", "front", multiply(base_lidar, lidar_camera));          // a chain down
  check("front", "base_link", invert(multiply(base_lidar, lidar_camera)));  // and up
  check("front", "lidar", invert(lidar_camera));  // T_camera_lidar from T_lidar_camera
  // Across the tree: up from gnss to base_link, down to front.
  check("gnss", "front", multiply(invert(base_gnss), multiply(base_lidar, lidar_camera)));
  check("front", "front", pose(0, 0, 0, 0, 0));
}

TEST(Transforms, LookupOfUnknownOrUnconnectedFramesIsNothing) {
  const TransformTree tree(
      {edge("base_link", "lidar", pose(0, 0, 1, 0, 2)), edge("map", "odom", pose(0, 0, 5, 5, 0))});
  EXPECT_FALSE(tree.lookup("base_link", "camera"));
  EXPECT_FALSE(tree.lookup("nowhere", "nowhere"));
  EXPECT_FALSE(tree.lookup("map", "lidar"));  // two trees
  EXPECT_TRUE(tree.lookup("odom", "map"));
}

TEST(Transforms, TheTreeRulesNameTheEntryAtFault) {
  const Matrix m = pose(0, 0, 1, 0, 0);
  std::size_t index = 99;
  EXPECT_EQ(forest_problem({edge("a", "b", m), edge("b", "b", m)}, index),
            "frame 'b' is its own parent");
  EXPECT_EQ(index, 1u);
  EXPECT_EQ(forest_problem({edge("a", "b", m), edge("c", "d", m), edge("c", "b", m)}, index),
            "frame 'b' has a parent already ('a'); a frame has one parent");
  EXPECT_EQ(index, 2u);
  EXPECT_EQ(forest_problem({edge("a", "b", m), edge("b", "c", m), edge("c", "a", m)}, index),
            "a cycle (child -> parent): a -> c -> b -> a");
  EXPECT_EQ(index, 2u);
  EXPECT_FALSE(forest_problem({edge("a", "b", m), edge("b", "c", m), edge("a", "d", m)}, index));
  EXPECT_THROW(TransformTree({edge("x", "y", m), edge("y", "x", m)}), std::invalid_argument);
}

TEST(Transforms, FrameNamesFollowTf2) {
  for (const char* good : {"base_link", "front", "velodyne_top", "cam0/optical", "a.b-c"})
    EXPECT_TRUE(is_valid_frame_name(good)) << good;
  for (const char* bad : {"", "/base_link", "has space", "tab\t", "quote\""})
    EXPECT_FALSE(is_valid_frame_name(bad)) << bad;
}

TEST(Transforms, TheWireFormCarriesEveryTransformUnchanged) {
  const std::vector<StaticTransform> in = {edge("base_link", "lidar", pose(0.1, 0.2, 1, 2, 3)),
                                           edge("lidar", "front", pose(-1.6, -1.5, 0.06, 0, 0))};
  std::vector<TransformStamped> storage;
  const TFMessage message = to_wire(in, 1'800'000'000'123'456'789LL, storage);
  ASSERT_EQ(message.transforms._length, 2u);
  EXPECT_EQ(message.transforms._buffer[0].header.stamp.sec, 1'800'000'000);
  EXPECT_EQ(message.transforms._buffer[0].header.stamp.nanosec, 123'456'789u);
  EXPECT_STREQ(message.transforms._buffer[1].header.frame_id, "lidar");
  EXPECT_STREQ(message.transforms._buffer[1].child_frame_id, "front");
  const auto out = from_wire(message);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].parent, in[i].parent);
    EXPECT_EQ(out[i].child, in[i].child);
    EXPECT_EQ(out[i].transform.translation_m, in[i].transform.translation_m);
    EXPECT_EQ(out[i].transform.rotation_xyzw, in[i].transform.rotation_xyzw);
  }
  EXPECT_STREQ(TypeSupport<TFMessage>::type_name(), "tf2_msgs::msg::dds_::TFMessage_");
}

}  // namespace
}  // namespace zeus::interface
