# What the stages hand each other: paths with arc length and curvature, speed profiles.
zeus_library(NAME zeus_reference_common
  SOURCES src/path.cpp src/speed_profile.cpp
  PUBLIC_LIBS Eigen3::Eigen)
