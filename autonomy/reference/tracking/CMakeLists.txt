# Tracking: constant-velocity Kalman filters, greedy nearest-neighbour association with static
# gates, trial period and lazy deletion, alpha-beta smoothing of size and confidence.
zeus_library(NAME zeus_reference_tracking
  SOURCES src/tracker.cpp
  PUBLIC_LIBS Eigen3::Eigen)
