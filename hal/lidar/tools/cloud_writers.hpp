// One revolution to a file a point-cloud tool opens: PCD and PLY through PCL's writers (binary,
// the PointXYZIRT fields velodyne_pointcloud users know), CSV with one point a line (VeloView's
// export columns), and the JSON summary line `decode --format json` prints.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "zeus/lidar/point_cloud.hpp"

namespace zeus::lidar::tool {

enum class CloudFormat { kPcd, kPly, kCsv, kJson };

// Throws std::runtime_error naming the file when it cannot be written.
void write_cloud(const PointCloud& cloud, CloudFormat format, const std::filesystem::path& path);
nlohmann::json cloud_summary(const PointCloud& cloud);
const char* extension(CloudFormat format);

}  // namespace zeus::lidar::tool
