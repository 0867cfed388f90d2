#include "zeus/lidar/pcl_conversion.hpp"

namespace zeus::lidar {
namespace {
template <typename Point>
void fill_header(const PointCloud& cloud, const std::string& frame_id,
                 pcl::PointCloud<Point>& out) {
  out.header.stamp = static_cast<std::uint64_t>(cloud.stamp_ns / 1000);
  out.header.frame_id = frame_id;
  out.header.seq = static_cast<std::uint32_t>(cloud.sequence);
  out.height = 1;
  out.width = static_cast<std::uint32_t>(out.points.size());
  out.is_dense = true;
}
}  // namespace

pcl::PointCloud<PointXYZIRT> to_pcl(const PointCloud& cloud, const std::string& frame_id) {
  pcl::PointCloud<PointXYZIRT> out;
  out.points.resize(cloud.points.size());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const LidarPoint& p = cloud.points[i];
    PointXYZIRT& q = out.points[i];
    q.x = p.x;
    q.y = p.y;
    q.z = p.z;
    q.intensity = p.intensity;
    q.ring = p.ring;
    q.time = p.time_s;
  }
  fill_header(cloud, frame_id, out);
  return out;
}

pcl::PointCloud<pcl::PointXYZI> to_pcl_xyzi(const PointCloud& cloud, const std::string& frame_id) {
  pcl::PointCloud<pcl::PointXYZI> out;
  out.points.resize(cloud.points.size());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const LidarPoint& p = cloud.points[i];
    pcl::PointXYZI& q = out.points[i];
    q.x = p.x;
    q.y = p.y;
    q.z = p.z;
    q.intensity = p.intensity;
  }
  fill_header(cloud, frame_id, out);
  return out;
}

}  // namespace zeus::lidar
