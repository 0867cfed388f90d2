// hal samples -> the ROS 2-shaped interface messages, field for field as the ROS 2 drivers fill
// them (nmea_navsat_driver, novatel_oem7_driver, velodyne_pointcloud, usb_cam). Pure functions;
// string and sequence fields point into the inputs (zero copy), so the inputs must outlive the
// publish call. Stamps are wall clock (CLOCK_REALTIME), as everywhere on the link.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "zeus/camera/camera.hpp"
#include "zeus/gnss/types.hpp"
#include "zeus/interface/messages.hpp"
#include "zeus/lidar/point_cloud.hpp"

namespace zeus::daemon {

// Monotonic host stamp -> wall clock, using the current offset between the two clocks.
std::int64_t wall_from_monotonic(std::int64_t monotonic_ns);

// NavSatStatus.status from the fix type: none -> NO_FIX, SBAS -> SBAS_FIX, differential and
// RTK -> GBAS_FIX, everything else -> FIX.
std::int8_t nav_sat_status(gnss::FixType type);
// Position covariance (ENU, m^2) and its type: the receiver's own when it reported one (KNOWN
// or DIAGONAL_KNOWN), else approximated from HDOP like nmea_navsat_driver (APPROXIMATED),
// else UNKNOWN with zeros.
void fill_position_covariance(const gnss::GnssFix& fix, interface::NavSatFix& out);

// `stamp_wall_ns`: the receiver's UTC when it has a date, else the host's arrival time.
interface::NavSatFix to_nav_sat_fix(const gnss::GnssFix& fix, const std::string& frame_id);
// ENU velocity in twist.linear (x east, y north, z up), as nmea_navsat_driver's vel topic.
interface::TwistWithCovarianceStamped to_twist(const gnss::GnssVelocity& velocity,
                                               const std::string& frame_id);
interface::GnssHeading to_heading(const gnss::GnssHeading& heading, const std::string& frame_id);
// IMU rates/accelerations rotated into the ROS body frame (x forward, y left, z up); the
// orientation from the newest INS attitude when there is one (else covariance[0] = -1,
// ROS's "no orientation").
interface::Imu to_imu(const gnss::GnssImu& imu, const std::optional<gnss::GnssAttitude>& attitude,
                      const std::string& frame_id);

// One revolution as an unordered PointCloud2 (height 1), the LidarPoint layout described by
// `fields` (x y z intensity time ring return_type laser_id); data borrows cloud.points.
struct PointCloudMessage {
  interface::PointCloud2 message {};
  interface::PointField fields[std::size(lidar::kPointFields)]{};
};
void to_point_cloud(const lidar::PointCloud& cloud, const std::string& frame_id,
                    PointCloudMessage& out);

// A BGR frame as Image: "bgr8" borrows the frame; "rgb8" converts into `scratch`.
interface::Image to_image(const camera::Frame& frame, const std::string& encoding,
                          const std::string& frame_id, cv::Mat& scratch);
interface::CompressedImage to_compressed_image(const camera::Frame& frame,
                                               const std::string& frame_id);

}  // namespace zeus::daemon
