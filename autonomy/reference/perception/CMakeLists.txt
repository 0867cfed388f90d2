# Perception: LIDAR ground plane and Euclidean clusters on a voxel grid (no PCL in the hot path;
# the plain-PCL pipeline beside it is the baseline it is measured and checked against).
zeus_library(NAME zeus_reference_perception
  SOURCES src/lidar_perception.cpp src/pcl_pipeline.cpp
  PUBLIC_LIBS zeus_reference_tracking Eigen3::Eigen
  PRIVATE_LIBS zeus::pcl)
