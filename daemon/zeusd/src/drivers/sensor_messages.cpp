#include "zeus/daemon/sensor_messages.hpp"

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "zeus/daemon/bus_recorder.hpp"
#include "zeus/daemon/event_loop.hpp"
#include "zeus/hal/clock.hpp"
#include "zeus/interface/time.hpp"

namespace zeus::daemon {

namespace {

char* text(const std::string& s) {
  return const_cast<char*>(s.c_str());  // the IDL's C strings are never written through
}

interface::Header header(std::int64_t wall_ns, const std::string& frame_id) {
  return {interface::to_time(wall_ns), text(frame_id)};
}

// Receiver UTC when it is a full date-time, else when the bytes arrived.
std::int64_t stamp_of(std::int64_t utc_ns, bool utc_has_date, std::int64_t host_monotonic_ns) {
  if (utc_ns > 0 && utc_has_date) return utc_ns;
  return wall_from_monotonic(host_monotonic_ns);
}

// nmea_navsat_driver's default "estimated position error" per fix quality, metres at HDOP 1.
double epe_quality_m(gnss::FixType type) {
  switch (type) {
    case gnss::FixType::kRtkFixed:
      return 0.02;
    case gnss::FixType::kDifferential:
    case gnss::FixType::kPpp:
      return 0.1;
    case gnss::FixType::kSbas:
      return 3.0;
    case gnss::FixType::kNone:
      return 1e6;
    default:
      return 4.0;
  }
}

}  // namespace

std::int64_t wall_from_monotonic(std::int64_t monotonic_ns) {
  return hal::realtime_ns() - (hal::monotonic_ns() - monotonic_ns);
}

std::int8_t nav_sat_status(gnss::FixType type) {
  switch (type) {
    case gnss::FixType::kNone:
      return sensor_msgs_msg_NavSatStatus_Constants_STATUS_NO_FIX;
    case gnss::FixType::kDifferential:
    case gnss::FixType::kSbas:
      return sensor_msgs_msg_NavSatStatus_Constants_STATUS_SBAS_FIX;
    case gnss::FixType::kRtkFloat:
    case gnss::FixType::kRtkFixed:
      return sensor_msgs_msg_NavSatStatus_Constants_STATUS_GBAS_FIX;
    default:
      return sensor_msgs_msg_NavSatStatus_Constants_STATUS_FIX;
  }
}

void fill_position_covariance(const gnss::GnssFix& fix, interface::NavSatFix& out) {
  const auto& c = fix.covariance_enu_m2;
  if (std::isfinite(c[0]) && std::isfinite(c[4]) && std::isfinite(c[8])) {
    bool diagonal = true;
    for (std::size_t i = 0; i < 9; ++i) {
      const bool on_diagonal = i % 4 == 0;
      const double v = std::isfinite(c[i]) ? c[i] : 0.0;
      out.position_covariance[i] = v;
      if (!on_diagonal && v != 0.0) diagonal = false;
    }
    out.position_covariance_type =
        diagonal ? sensor_msgs_msg_NavSatFix_Constants_COVARIANCE_TYPE_DIAGONAL_KNOWN
                 : sensor_msgs_msg_NavSatFix_Constants_COVARIANCE_TYPE_KNOWN;
    return;
  }
  for (double& v : out.position_covariance) v = 0.0;
  if (std::isfinite(fix.hdop) && fix.type != gnss::FixType::kNone) {
    const double sigma_m = fix.hdop * epe_quality_m(fix.type);
    out.position_covariance[0] = sigma_m * sigma_m;
    out.position_covariance[4] = sigma_m * sigma_m;
    out.position_covariance[8] = 4.0 * sigma_m * sigma_m;  // vertical: twice the horizontal
    out.position_covariance_type = sensor_msgs_msg_NavSatFix_Constants_COVARIANCE_TYPE_APPROXIMATED;
    return;
  }
  out.position_covariance_type = sensor_msgs_msg_NavSatFix_Constants_COVARIANCE_TYPE_UNKNOWN;
}

interface::NavSatFix to_nav_sat_fix(const gnss::GnssFix& fix, const std::string& frame_id) {
  interface::NavSatFix out {};
  out.header = header(stamp_of(fix.utc_ns, fix.utc_has_date, fix.stamp_ns), frame_id);
  out.status.status = nav_sat_status(fix.type);
  out.status.service = sensor_msgs_msg_NavSatStatus_Constants_SERVICE_GPS;
  out.latitude = fix.lat_deg;
  out.longitude = fix.lon_deg;
  // NavSatFix altitude is above the WGS84 ellipsoid.
  out.altitude = std::isfinite(fix.alt_hae_m) ? fix.alt_hae_m
                 : std::isfinite(fix.alt_msl_m) && std::isfinite(fix.geoid_sep_m)
                     ? fix.alt_msl_m + fix.geoid_sep_m
                     : fix.alt_msl_m;
  fill_position_covariance(fix, out);
  return out;
}

interface::TwistWithCovarianceStamped to_twist(const gnss::GnssVelocity& velocity,
                                               const std::string& frame_id) {
  interface::TwistWithCovarianceStamped out {};
  out.header = header(stamp_of(velocity.utc_ns, velocity.utc_ns > 0, velocity.stamp_ns), frame_id);
  double east = velocity.east_mps, north = velocity.north_mps;
  if ((!std::isfinite(east) || !std::isfinite(north)) && std::isfinite(velocity.speed_mps) &&
      std::isfinite(velocity.course_rad)) {
    east = velocity.speed_mps * std::sin(velocity.course_rad);
    north = velocity.speed_mps * std::cos(velocity.course_rad);
  }
  out.twist.twist.linear.x = std::isfinite(east) ? east : 0.0;
  out.twist.twist.linear.y = std::isfinite(north) ? north : 0.0;
  out.twist.twist.linear.z = std::isfinite(velocity.up_mps) ? velocity.up_mps : 0.0;
  if (!std::isfinite(east) || !std::isfinite(north)) out.twist.covariance[0] = -1.0;
  return out;
}

interface::GnssHeading to_heading(const gnss::GnssHeading& heading, const std::string& frame_id) {
  interface::GnssHeading out {};
  out.header = header(stamp_of(heading.utc_ns, heading.utc_ns > 0, heading.stamp_ns), frame_id);
  out.valid = std::isfinite(heading.heading_rad);
  out.heading_rad = out.valid ? heading.heading_rad : 0.0;
  out.heading_variance_rad2 = std::isfinite(heading.heading_sigma_rad)
                                  ? heading.heading_sigma_rad * heading.heading_sigma_rad
                                  : -1.0;
  out.pitch_rad = std::isfinite(heading.pitch_rad) ? heading.pitch_rad : 0.0;
  out.baseline_m = std::isfinite(heading.baseline_m) ? heading.baseline_m : 0.0;
  return out;
}

interface::Imu to_imu(const gnss::GnssImu& imu, const std::optional<gnss::GnssAttitude>& attitude,
                      const std::string& frame_id) {
  interface::Imu out {};
  out.header = header(stamp_of(imu.utc_ns, imu.utc_ns > 0, imu.stamp_ns), frame_id);
  const auto finite_or_zero = [](double v) { return std::isfinite(v) ? v : 0.0; };
  // Receiver vehicle frame (x right, y forward, z up) -> ROS body (x forward, y left, z up).
  const auto& w = imu.angular_rate_radps;
  const auto& a = imu.accel_mps2;
  out.angular_velocity = {finite_or_zero(w[1]), -finite_or_zero(w[0]), finite_or_zero(w[2])};
  out.linear_acceleration = {finite_or_zero(a[1]), -finite_or_zero(a[0]), finite_or_zero(a[2])};
  if (!std::isfinite(w[0])) out.angular_velocity_covariance[0] = -1.0;
  if (!std::isfinite(a[0])) out.linear_acceleration_covariance[0] = -1.0;
  if (attitude && std::isfinite(attitude->azimuth_rad)) {
    // ENU yaw is counter-clockwise from east; the receiver's azimuth is clockwise from north.
    const double yaw = std::numbers::pi / 2 - attitude->azimuth_rad;
    const double pitch = finite_or_zero(attitude->pitch_rad);
    const double roll = finite_or_zero(attitude->roll_rad);
    const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
    const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
    const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
    out.orientation = {sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                       cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy};
    for (std::size_t i = 0; i < 3; ++i) {
      const double s = attitude->sigma_rad[i];
      out.orientation_covariance[i * 4] = std::isfinite(s) ? s * s : 0.0;
    }
  } else {
    out.orientation.w = 1.0;
    out.orientation_covariance[0] = -1.0;
  }
  return out;
}

void to_point_cloud(const lidar::PointCloud& cloud, const std::string& frame_id,
                    PointCloudMessage& out) {
  for (std::size_t i = 0; i < std::size(lidar::kPointFields); ++i) {
    const auto& f = lidar::kPointFields[i];
    out.fields[i] = {const_cast<char*>(f.name), f.offset, f.datatype, f.count};
  }
  auto& m = out.message;
  m.header = header(cloud.stamp_ns, frame_id);
  m.height = 1;
  m.width = static_cast<std::uint32_t>(cloud.points.size());
  interface::borrow(m.fields, out.fields, std::size(out.fields));
  m.is_bigendian = false;
  m.point_step = sizeof(lidar::LidarPoint);
  m.row_step = m.point_step * m.width;
  // LidarPoint is trivial and tightly laid out as the fields say: no copy.
  interface::borrow(
      m.data, reinterpret_cast<std::uint8_t*>(const_cast<lidar::LidarPoint*>(cloud.points.data())),
      cloud.points.size() * sizeof(lidar::LidarPoint));
  m.is_dense = true;  // the decoder drops invalid returns instead of writing NaNs
}

interface::Image to_image(const camera::Frame& frame, const std::string& encoding,
                          const std::string& frame_id, cv::Mat& scratch) {
  const cv::Mat* pixels = &frame.image;
  if (encoding == "rgb8") {
    cv::cvtColor(frame.image, scratch, cv::COLOR_BGR2RGB);
    pixels = &scratch;
  } else if (!frame.image.isContinuous()) {
    scratch = frame.image.clone();
    pixels = &scratch;
  }
  interface::Image out {};
  out.header = header(wall_from_monotonic(frame.stamp_ns), frame_id);
  out.height = static_cast<std::uint32_t>(pixels->rows);
  out.width = static_cast<std::uint32_t>(pixels->cols);
  out.encoding = text(encoding);
  out.is_bigendian = 0;
  out.step = static_cast<std::uint32_t>(pixels->cols * pixels->elemSize());
  interface::borrow(out.data, pixels->data, out.step * out.height);
  return out;
}

interface::CompressedImage to_compressed_image(const camera::Frame& frame,
                                               const std::string& frame_id) {
  static char kJpeg[] = "jpeg";
  interface::CompressedImage out {};
  out.header = header(wall_from_monotonic(frame.stamp_ns), frame_id);
  out.format = kJpeg;
  interface::borrow(out.data, const_cast<std::uint8_t*>(frame.jpeg.data()), frame.jpeg.size());
  return out;
}

}  // namespace zeus::daemon
