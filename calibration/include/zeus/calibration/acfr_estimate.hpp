// ACFR's cam_lidar_calibration writes one row (roll, pitch, yaw, x, y, z of T_lidar_camera) per
// calibration from three poses. Its result is not the plain mean of those rows: its assess step
// (scripts/visualise_results.py) first drops every row more than 2 standard deviations from the
// mean in any parameter, taking roll, pitch, yaw, x, y and z in turn, then averages each
// parameter over the remaining values within 2 standard deviations of their own mean (z-scores
// with the population deviation). zeus reads the file the same way so that "ACFR's result" means
// the numbers ACFR's tool reports and uses.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

namespace zeus::calibration {

using AcfrRow = std::array<double, 6>;  // roll, pitch, yaw (rad), x, y, z (m)

struct AcfrEstimate {
  Eigen::Matrix<double, 6, 1> value = Eigen::Matrix<double, 6, 1>::Zero();       // ACFR's result
  Eigen::Matrix<double, 6, 1> spread = Eigen::Matrix<double, 6, 1>::Zero();      // 1 sd of the kept
  Eigen::Matrix<double, 6, 1> plain_mean = Eigen::Matrix<double, 6, 1>::Zero();  // of all rows
  std::size_t rows = 0;                                                          // in the file
  std::size_t kept_rows = 0;  // after the first (whole-row) filter
};

// Needs at least one row. A parameter that does not vary keeps all its values (ACFR's z-score
// would divide by zero there).
AcfrEstimate acfr_estimate(const std::vector<AcfrRow>& rows);

}  // namespace zeus::calibration
