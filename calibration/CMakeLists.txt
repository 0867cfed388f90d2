# Camera intrinsics and camera-LIDAR extrinsics from a checkerboard (docs/calibration.md).
zeus_library(NAME zeus_calibration
  SOURCES src/board.cpp src/pose_refinement.cpp
  PUBLIC_LIBS zeus::opencv
  PRIVATE_LIBS Ceres::ceres)
