// The LIDAR's intensity-dependent range error (range walk), measured on the boards themselves
// and taken out of their returns before the planes are fitted.
#pragma once

#include <string>
#include <vector>

#include "zeus/calibration/lidar_board.hpp"

namespace zeus::calibration {

// Weak echoes read long: on a printed board the black squares' returns lie centimetres behind
// the white ones on the same flat surface, so a plane fitted to both sits behind the surface the
// camera sees. The board is flat, so whatever offset from its own plane goes with a return's
// intensity is the sensor's, not the geometry's: returns are grouped by intensity, the groups
// below the median are compared with the brighter half (whose range error is the smallest), and
// a group whose mean offset differs by more than 4 standard errors is moved along its beams by
// that offset; then each board's plane is fitted again. Nothing moves for a LIDAR without the
// effect, or a cloud without intensities. Returns a sentence saying what was corrected ("" for
// nothing).
std::string correct_range_walk(const std::vector<LidarBoard*>& boards);

}  // namespace zeus::calibration
