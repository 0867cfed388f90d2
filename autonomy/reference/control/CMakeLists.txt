# Model predictive control of the kinematic bicycle: SQP over a condensed dense QP solved by a
# primal-dual interior-point method (docs/autonomy.md, "Control"). Ceres only for its Jet
# (forward-mode autodiff) type, which linearises the model exactly.
zeus_library(NAME zeus_reference_control
  SOURCES src/dense_qp.cpp src/nmpc.cpp src/timed_reference.cpp
  PUBLIC_LIBS zeus_reference_common Eigen3::Eigen
  PRIVATE_LIBS Ceres::ceres)
