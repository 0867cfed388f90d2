// Conversions to pcl::PointCloud (target zeus_hal_lidar_pcl). PointXYZIRT mirrors the point
// type of ROS velodyne_pointcloud so PCL-based stacks can keep their filters.
#pragma once

#define PCL_NO_PRECOMPILE
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "zeus/lidar/point_cloud.hpp"

namespace zeus::lidar {

// PCL_ADD_POINT4D is PCL's anonymous-union layout; clang flags it under -Wpedantic.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wgnu-anonymous-struct"
#pragma clang diagnostic ignored "-Wnested-anon-types"
#endif
struct EIGEN_ALIGN16 PointXYZIRT {
  PCL_ADD_POINT4D;
  float intensity;
  std::uint16_t ring;
  float time;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
#if defined(__clang__)
#pragma clang diagnostic pop
#endif

// Header stamp in microseconds (PCL's convention), frame_id as given.
pcl::PointCloud<PointXYZIRT> to_pcl(const PointCloud& cloud, const std::string& frame_id);
pcl::PointCloud<pcl::PointXYZI> to_pcl_xyzi(const PointCloud& cloud, const std::string& frame_id);

}  // namespace zeus::lidar

POINT_CLOUD_REGISTER_POINT_STRUCT(zeus::lidar::PointXYZIRT,
                                  (float, x, x)(float, y, y)(float, z,
                                                             z)(float, intensity,
                                                                intensity)(std::uint16_t, ring,
                                                                           ring)(float, time, time))
