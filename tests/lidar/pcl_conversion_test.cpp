// The PCL conversions: every point's fields, in order, and PCL's header conventions.
#include "zeus/lidar/pcl_conversion.hpp"

#include <gtest/gtest.h>

namespace zeus::lidar {
namespace {

PointCloud two_points() {
  PointCloud cloud;
  cloud.stamp_ns = 1'700'000'000'123'456'789;
  cloud.sequence = 42;
  cloud.points.push_back({1.5F, -2.0F, 0.25F, 17.0F, 0.001F, 3, 0, 5});
  cloud.points.push_back({-4.0F, 8.5F, -1.0F, 255.0F, 0.099F, 15, 1, 9});
  return cloud;
}

template <class Point>
void expect_header(const pcl::PointCloud<Point>& out) {
  EXPECT_EQ(out.header.stamp, 1'700'000'000'123'456U);  // microseconds, truncated
  EXPECT_EQ(out.header.frame_id, "velodyne");
  EXPECT_EQ(out.header.seq, 42U);
  EXPECT_EQ(out.height, 1U);
  EXPECT_EQ(out.width, 2U);
  EXPECT_TRUE(out.is_dense);
}

TEST(PclConversion, XyzirtCarriesEveryFieldOfEachPoint) {
  const auto cloud = two_points();
  const auto out = to_pcl(cloud, "velodyne");
  ASSERT_EQ(out.points.size(), 2U);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& p = cloud.points[i];
    const auto& q = out.points[i];
    EXPECT_EQ(q.x, p.x);
    EXPECT_EQ(q.y, p.y);
    EXPECT_EQ(q.z, p.z);
    EXPECT_EQ(q.intensity, p.intensity);
    EXPECT_EQ(q.ring, p.ring);
    EXPECT_EQ(q.time, p.time_s);
  }
  expect_header(out);
}

TEST(PclConversion, XyziCarriesPositionAndIntensity) {
  const auto cloud = two_points();
  const auto out = to_pcl_xyzi(cloud, "velodyne");
  ASSERT_EQ(out.points.size(), 2U);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(out.points[i].x, cloud.points[i].x);
    EXPECT_EQ(out.points[i].y, cloud.points[i].y);
    EXPECT_EQ(out.points[i].z, cloud.points[i].z);
    EXPECT_EQ(out.points[i].intensity, cloud.points[i].intensity);
  }
  expect_header(out);
}

TEST(PclConversion, AnEmptyCloudIsAnEmptyDenseRow) {
  const auto out = to_pcl(PointCloud{}, "velodyne");
  EXPECT_TRUE(out.points.empty());
  EXPECT_EQ(out.width, 0U);
  EXPECT_EQ(out.height, 1U);
}

}  // namespace
}  // namespace zeus::lidar
