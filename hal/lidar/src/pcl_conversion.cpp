#include "zeus/lidar/pcl_conversion.hpp"

namespace zeus::lidar {
namespace {

// Every point's position and intensity, `more` copying what the point type adds, and the
// header; one pass over the cloud.
template <typename Point, typename More>
pcl::PointCloud<Point> convert(const PointCloud& cloud, const std::string& frame_id, More more) {
  pcl::PointCloud<Point> out;
  out.points.resize(cloud.points.size());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const LidarPoint& p = cloud.points[i];
    Point& q = out.points[i];
    q.x = p.x;
    q.y = p.y;
    q.z = p.z;
    q.intensity = p.intensity;
    more(p, q);
  }
  out.header.stamp = static_cast<std::uint64_t>(cloud.stamp_ns / 1000);
  out.header.frame_id = frame_id;
  out.header.seq = static_cast<std::uint32_t>(cloud.sequence);
  out.height = 1;
  out.width = static_cast<std::uint32_t>(out.points.size());
  out.is_dense = true;
  return out;
}

}  // namespace

pcl::PointCloud<PointXYZIRT> to_pcl(const PointCloud& cloud, const std::string& frame_id) {
  return convert<PointXYZIRT>(cloud, frame_id, [](const LidarPoint& p, PointXYZIRT& q) {
    q.ring = p.ring;
    q.time = p.time_s;
  });
}

pcl::PointCloud<pcl::PointXYZI> to_pcl_xyzi(const PointCloud& cloud, const std::string& frame_id) {
  return convert<pcl::PointXYZI>(cloud, frame_id, [](const LidarPoint&, pcl::PointXYZI&) {});
}

}  // namespace zeus::lidar
