// hal samples -> ROS 2-shaped messages, field by field.
#include "zeus/daemon/sensor_messages.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "zeus/daemon/event_loop.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/interface/time.hpp"

namespace zeus::daemon {
namespace {

const std::string kFrame = "gps";

gnss::GnssFix fix_with(gnss::FixType type, double hdop) {
  gnss::GnssFix f;
  f.stamp_ns = hal::monotonic_ns();
  f.lat_deg = 43.5;
  f.lon_deg = -79.25;
  f.alt_msl_m = 70.0;
  f.geoid_sep_m = -35.0;
  f.type = type;
  f.hdop = hdop;
  return f;
}

TEST(SensorMessages, NavSatStatusFollowsTheFixType) {
  EXPECT_EQ(nav_sat_status(gnss::FixType::kNone), -1);
  EXPECT_EQ(nav_sat_status(gnss::FixType::kAutonomous), 0);
  EXPECT_EQ(nav_sat_status(gnss::FixType::kSbas), 1);
  EXPECT_EQ(nav_sat_status(gnss::FixType::kDifferential), 1);
  EXPECT_EQ(nav_sat_status(gnss::FixType::kRtkFixed), 2);
  EXPECT_EQ(nav_sat_status(gnss::FixType::kRtkFloat), 2);
}

TEST(SensorMessages, FixWithoutReceiverCovarianceIsApproximatedFromHdop) {
  const auto m = to_nav_sat_fix(fix_with(gnss::FixType::kAutonomous, 1.5), kFrame);
  EXPECT_EQ(m.latitude, 43.5);
  EXPECT_EQ(m.longitude, -79.25);
  EXPECT_DOUBLE_EQ(m.altitude, 35.0);  // above the ellipsoid: MSL + geoid separation
  EXPECT_STREQ(m.header.frame_id, "gps");
  EXPECT_EQ(m.position_covariance_type,
            sensor_msgs_msg_NavSatFix_Constants_COVARIANCE_TYPE_APPROXIMATED);
  EXPECT_DOUBLE_EQ(m.position_covariance[0], 36.0);  // (1.5 * 4 m)^2
  EXPECT_DOUBLE_EQ(m.position_covariance[4], 36.0);
  EXPECT_DOUBLE_EQ(m.position_covariance[8], 144.0);
  // Stamped at arrival (no receiver date): within a second of now.
  EXPECT_NEAR(static_cast<double>(interface::to_ns(m.header.stamp)),
              static_cast<double>(hal::realtime_ns()), 1e9);
}

TEST(SensorMessages, ReceiverCovarianceIsUsedAsIs) {
  auto f = fix_with(gnss::FixType::kRtkFixed, 0.8);
  f.covariance_enu_m2 = {0.01, 0, 0, 0, 0.02, 0, 0, 0, 0.04};
  f.utc_ns = 1'700'000'000'123'000'000;
  f.utc_has_date = true;
  auto m = to_nav_sat_fix(f, kFrame);
  EXPECT_EQ(m.position_covariance_type,
            sensor_msgs_msg_NavSatFix_Constants_COVARIANCE_TYPE_DIAGONAL_KNOWN);
  EXPECT_EQ(m.position_covariance[4], 0.02);
  EXPECT_EQ(interface::to_ns(m.header.stamp), f.utc_ns);  // the receiver's own time
  f.covariance_enu_m2[1] = f.covariance_enu_m2[3] = 0.005;
  m = to_nav_sat_fix(f, kFrame);
  EXPECT_EQ(m.position_covariance_type, sensor_msgs_msg_NavSatFix_Constants_COVARIANCE_TYPE_KNOWN);
  m = to_nav_sat_fix(fix_with(gnss::FixType::kNone, gnss::kUnknown), kFrame);
  EXPECT_EQ(m.position_covariance_type,
            sensor_msgs_msg_NavSatFix_Constants_COVARIANCE_TYPE_UNKNOWN);
}

TEST(SensorMessages, VelocityFromSpeedAndCourseIsEastNorthUp) {
  gnss::GnssVelocity v;
  v.stamp_ns = hal::monotonic_ns();
  v.speed_mps = 2.0;
  v.course_rad = M_PI / 2;  // due east
  const auto m = to_twist(v, kFrame);
  EXPECT_NEAR(m.twist.twist.linear.x, 2.0, 1e-12);
  EXPECT_NEAR(m.twist.twist.linear.y, 0.0, 1e-12);
}

TEST(SensorMessages, HeadingVarianceAndValidity) {
  gnss::GnssHeading h;
  h.heading_rad = 1.0;
  h.heading_sigma_rad = 0.1;
  auto m = to_heading(h, kFrame);
  EXPECT_TRUE(m.valid);
  EXPECT_NEAR(m.heading_variance_rad2, 0.01, 1e-15);
  EXPECT_EQ(m.baseline_m, 0.0);
  m = to_heading(gnss::GnssHeading{}, kFrame);
  EXPECT_FALSE(m.valid);
  EXPECT_EQ(m.heading_variance_rad2, -1.0);
}

TEST(SensorMessages, ImuIsRotatedIntoTheRosBodyFrame) {
  gnss::GnssImu imu;
  imu.accel_mps2 = {0.5, 2.0, 9.8};  // receiver: x right, y forward, z up
  imu.angular_rate_radps = {0.0, 0.0, 0.3};
  auto m = to_imu(imu, std::nullopt, kFrame);
  EXPECT_EQ(m.linear_acceleration.x, 2.0);
  EXPECT_EQ(m.linear_acceleration.y, -0.5);
  EXPECT_EQ(m.angular_velocity.z, 0.3);
  EXPECT_EQ(m.orientation_covariance[0], -1.0);  // no attitude: orientation unknown
  gnss::GnssAttitude north;
  north.roll_rad = north.pitch_rad = 0.0;
  north.azimuth_rad = 0.0;  // facing north = ENU yaw +90 degrees
  m = to_imu(imu, north, kFrame);
  EXPECT_NEAR(m.orientation.z, std::sin(M_PI / 4), 1e-12);
  EXPECT_NEAR(m.orientation.w, std::cos(M_PI / 4), 1e-12);
}

TEST(SensorMessages, PointCloudBorrowsThePointsWithVelodyneFields) {
  lidar::PointCloud cloud;
  cloud.stamp_ns = 1'700'000'000'000'000'000;
  cloud.points.resize(3);
  cloud.points[1].x = 1.5f;
  cloud.points[1].ring = 7;
  PointCloudMessage out;
  const std::string frame_id = "velodyne";  // borrowed by the message: must outlive it
  to_point_cloud(cloud, frame_id, out);
  const auto& m = out.message;
  EXPECT_EQ(m.width, 3u);
  EXPECT_EQ(m.height, 1u);
  EXPECT_EQ(m.point_step, 24u);
  EXPECT_EQ(m.row_step, 72u);
  EXPECT_EQ(m.data._length, 72u);
  EXPECT_EQ(static_cast<const void*>(m.data._buffer),
            static_cast<const void*>(cloud.points.data()));
  EXPECT_EQ(interface::to_ns(m.header.stamp), cloud.stamp_ns);
  bool has_ring = false;
  for (std::uint32_t i = 0; i < m.fields._length; ++i) {
    const auto& f = m.fields._buffer[i];
    if (std::strcmp(f.name, "ring") == 0) {
      has_ring = true;
      EXPECT_EQ(f.datatype, sensor_msgs_msg_PointField_Constants_UINT16);
      std::uint16_t ring = 0;
      std::memcpy(&ring, m.data._buffer + m.point_step + f.offset, sizeof ring);
      EXPECT_EQ(ring, 7);
    }
  }
  EXPECT_TRUE(has_ring);
}

TEST(SensorMessages, ImageRgb8SwapsChannelsAndBgr8Borrows) {
  camera::Frame frame;
  frame.stamp_ns = hal::monotonic_ns();
  frame.image = cv::Mat(2, 3, CV_8UC3, cv::Scalar(10, 20, 30));  // B G R
  cv::Mat scratch;
  // Named strings: the message borrows them (a temporary would dangle after the call).
  const std::string rgb8 = "rgb8", bgr8 = "bgr8", cam = "cam";
  auto m = to_image(frame, rgb8, cam, scratch);
  EXPECT_EQ(m.width, 3u);
  EXPECT_EQ(m.height, 2u);
  EXPECT_EQ(m.step, 9u);
  EXPECT_STREQ(m.encoding, "rgb8");
  ASSERT_EQ(m.data._length, 18u);
  EXPECT_EQ(m.data._buffer[0], 30);
  EXPECT_EQ(m.data._buffer[2], 10);
  m = to_image(frame, bgr8, cam, scratch);
  EXPECT_EQ(m.data._buffer, frame.image.data);
  EXPECT_EQ(m.data._buffer[0], 10);
  frame.jpeg = {0xFF, 0xD8, 0xFF, 0xD9};
  const auto c = to_compressed_image(frame, cam);
  EXPECT_STREQ(c.format, "jpeg");
  EXPECT_EQ(c.data._length, 4u);
}

}  // namespace
}  // namespace zeus::daemon
