# Camera intrinsics and camera-LIDAR extrinsics from a checkerboard (docs/calibration.md).
zeus_library(NAME zeus_calibration
  SOURCES
    src/board.cpp
    src/camera_model.cpp
    src/camera_io.cpp
    src/cloud_io.cpp
    src/corners.cpp
    src/intrinsics.cpp
    src/camera_board.cpp
    src/euclidean_clusters.cpp
    src/lidar_board.cpp
    src/plane_ransac.cpp
    src/range_walk.cpp
    src/extrinsics.cpp
    src/result_io.cpp
    src/acfr_estimate.cpp
    src/overlay.cpp
    src/dataset.cpp
    src/capture.cpp
  PUBLIC_LIBS zeus_hal_config zeus::opencv Eigen3::Eigen
  PRIVATE_LIBS zeus::pcl Ceres::ceres yaml-cpp fmt::fmt Threads::Threads)

zeus_executable(NAME zeus-calib SOURCES tool/main.cpp tool/capture.cpp
  LIBS zeus_calibration zeus_client zeus_interface CLI11::CLI11 fmt::fmt)
