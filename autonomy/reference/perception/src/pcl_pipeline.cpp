#include "zeus/reference/perception/pcl_pipeline.hpp"

#include <pcl/filters/crop_box.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <unordered_set>

namespace zeus::reference {

PerceptionResult pcl_perception(const PerceptionConfig& config,
                                const std::vector<Eigen::Vector3f>& points) {
  PerceptionResult out;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    (*cloud)[i] = pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z());

  const CropBox& b = config.crop;
  pcl::CropBox<pcl::PointXYZ> crop;
  crop.setInputCloud(cloud);
  crop.setMin(Eigen::Vector4f(static_cast<float>(b.x_min), static_cast<float>(b.y_min),
                              static_cast<float>(b.z_min), 1));
  crop.setMax(Eigen::Vector4f(static_cast<float>(b.x_max), static_cast<float>(b.y_max),
                              static_cast<float>(b.z_max), 1));
  pcl::IndicesPtr cropped(new pcl::Indices);
  crop.filter(*cropped);

  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(config.ground_threshold);
  seg.setInputCloud(cloud);
  seg.setIndices(cropped);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  if (coefficients.values.size() == 4 && std::abs(coefficients.values[2]) > 1e-6) {
    const double c = coefficients.values[2];
    out.ground = {-coefficients.values[0] / c, -coefficients.values[1] / c,
                  -coefficients.values[3] / c};
  }

  const std::unordered_set<pcl::index_t> ground(inliers.indices.begin(), inliers.indices.end());
  pcl::IndicesPtr obstacles(new pcl::Indices);
  for (pcl::index_t i : *cropped)
    if (!ground.count(i)) obstacles->push_back(i);
  out.obstacle_indices.assign(obstacles->begin(), obstacles->end());

  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud, obstacles);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(config.cluster_tolerance);
  ec.setMinClusterSize(config.min_cluster_points);
  ec.setMaxClusterSize(config.max_cluster_points);
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  ec.setIndices(obstacles);
  std::vector<pcl::PointIndices> found;
  ec.extract(found);
  for (const pcl::PointIndices& pi : found) {
    Cluster cl;
    cl.indices.assign(pi.indices.begin(), pi.indices.end());
    std::sort(cl.indices.begin(), cl.indices.end());
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    cl.min = cl.max = points[cl.indices.front()];
    for (std::uint32_t i : cl.indices) {
      sum += points[i];
      cl.min = cl.min.cwiseMin(points[i]);
      cl.max = cl.max.cwiseMax(points[i]);
    }
    cl.centroid = sum / static_cast<float>(cl.indices.size());
    out.clusters.push_back(std::move(cl));
  }
  std::sort(out.clusters.begin(), out.clusters.end(), [](const Cluster& x, const Cluster& y) {
    return x.indices.size() != y.indices.size() ? x.indices.size() > y.indices.size()
                                                : x.indices.front() < y.indices.front();
  });
  return out;
}

}  // namespace zeus::reference
